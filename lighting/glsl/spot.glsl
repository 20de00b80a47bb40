// spot = 0 outside the cone (c < cos cutoff, c = -l.s), c^exponent inside, 0^0 = 1. The cone's
// edge is lit: cosCutoff comes already lowered by 1e-6 (kSpotEdgeFloat, model.hpp), as float
// rounds c; for a 90-degree cutoff it is exactly 0, so nothing behind a spot is lit.
float meshlitSpot(vec3 l, vec3 s, float cosCutoff, float exponent) {
  float c = -dot(l, s);
  if (c < cosCutoff) return 0.0;
  return meshlitUnitPower(c, exponent);
}
