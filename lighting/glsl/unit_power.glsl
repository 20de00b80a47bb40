// x^e for a cosine x of two unit vectors (mathematically in [0, 1]), e >= 0, with 0^0 = 1.
// Float rounds such a cosine by some ulps either way: where it comes out within 4 ulps of 1
// (2^-22, meshlitUnitPowerBand: kUnitPowerFloat in model.hpp, set by shader.cpp) it is taken
// as 1, so that an exact highlight or spot axis stays 1 under any exponent (x^1e30 of 1 - 1e-7 would be 0, and of 1 + 1e-7, inf). Only
// those 4 ulps: a band of 1e-6 flattened the core of a highlight of shininess 1e6 to 1.
float meshlitUnitPower(float x, float e) {
  if (e == 0.0) return 1.0;
  return x >= 1.0 - meshlitUnitPowerBand ? 1.0 : pow(max(x, 0.0), e);
}
