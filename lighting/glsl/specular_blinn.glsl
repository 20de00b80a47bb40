// Blinn: max(n.h, 0)^s with h = normalize(l + v); 0 where l + v = 0 (no halfway vector);
// 0^0 = 1. The caller gates it by n.l > 0. l and v are float's unit vectors, each some 1e-7
// off: |l + v| below 1e-6 is taken as 0, where h would be a direction of rounding noise.
float meshlitSpecular(vec3 n, vec3 l, vec3 v, float shininess) {
  vec3 h = l + v;
  float hh = dot(h, h);
  if (hh < 1e-12) return 0.0;
  return meshlitUnitPower(dot(n, h * inversesqrt(hh)), shininess);
}
