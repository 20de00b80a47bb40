// l and d for a point light at lightP: the unit vector from P to the light and the distance.
// Where P is at the light there is no direction: l = n. "At" is within meshlitAtPoint, the
// few ulps by which float places P and the light in this scene (vtk_scene.cpp): closer than
// that, the direction would be rounding noise, and a light placed exactly on a vertex would
// not light it. The length is taken as m·|v/m|, m the largest component, so that neither
// 1e-20 nor 1e20 squares out of float's range.
vec4 meshlitPointLight(vec3 lightP, vec3 P, vec3 n) {
  vec3 toLight = lightP - P;
  float m = max(max(abs(toLight.x), abs(toLight.y)), abs(toLight.z));
  if (!(m > meshlitAtPoint)) return vec4(n, 0.0);
  vec3 w = toLight / m;
  float r = inversesqrt(dot(w, w));
  return vec4(w * r, m / r);
}
