// att = 1 / (a + b d + c d^2); a zero denominator (a = 0 at d = 0) saturates: the floor is
// the contract's 1e-20, in the units the coefficients were scaled to (w).
float meshlitAttenuation(vec4 abc_floor, float d) {
  vec3 abc = abc_floor.xyz;
  return 1.0 / max(abc.x + abc.y * d + abc.z * d * d, abc_floor.w);
}
