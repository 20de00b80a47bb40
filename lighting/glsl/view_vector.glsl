// v: unit vector from P to the eye (the origin of eye coordinates); n where P is at the eye,
// "at" being within meshlitAtPoint, as for a point light (point_light_vector.glsl).
// Scale-safe as meshlitNormalize.
vec3 meshlitViewVector(vec3 P, vec3 n) {
  float m = max(max(abs(P.x), abs(P.y)), abs(P.z));
  if (!(m > meshlitAtPoint)) return n;
  vec3 w = -P / m;
  return w * inversesqrt(dot(w, w));
}
