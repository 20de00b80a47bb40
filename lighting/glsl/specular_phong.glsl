// Phong: max(r.v, 0)^s with r = 2 (l.n) n - l; 0^0 = 1. The caller gates it by n.l > 0.
float meshlitSpecular(vec3 n, vec3 l, vec3 v, float shininess) {
  vec3 r = 2.0 * dot(l, n) * n - l;
  return meshlitUnitPower(dot(r, v), shininess);
}
