// A unit vector, or the zero vector for a zero input (normalize(0) is undefined in GLSL).
// Divided by its largest component first: dot(v, v) underflows below about 1e-19 and
// overflows above about 1e19 in float, both of which valid scenes reach. (Branch-free: a
// fast path for the usual range, tried, made the Phong frame slower on llvmpipe, which runs
// both sides of a branch.)
vec3 meshlitNormalize(vec3 v) {
  float m = max(max(abs(v.x), abs(v.y)), abs(v.z));
  if (!(m > 0.0)) return vec3(0.0);
  vec3 w = v / m;
  return w * inversesqrt(dot(w, w));
}
