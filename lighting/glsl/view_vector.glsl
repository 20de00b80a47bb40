// v: unit vector from P to the eye (the origin of eye coordinates); n where P is at the eye.
// Scale-safe as meshlitNormalize: a point 1e-20 from the eye is not at it.
vec3 meshlitViewVector(vec3 P, vec3 n) {
  float m = max(max(abs(P.x), abs(P.y)), abs(P.z));
  if (!(m > 0.0)) return n;
  vec3 w = -P / m;
  return w * inversesqrt(dot(w, w));
}
