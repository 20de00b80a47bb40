// Flat shading's per-face values, stored per drawn triangle (gl_PrimitiveID counts triangles,
// and every triangle of a polygon's fan holds the polygon's values): texel 2t is the face
// normal in model coordinates, texel 2t + 1 the offset from the polygon's first vertex to its
// centroid, also in model coordinates (small, so single precision keeps it; the vertex itself
// goes through VTK's matrices with their shift and scale).
uniform samplerBuffer meshlitFaceValues;

vec3 meshlitFaceNormal() {
  return texelFetch(meshlitFaceValues, 2 * gl_PrimitiveID).xyz;
}

vec3 meshlitFaceCentroidOffset() {
  return texelFetch(meshlitFaceValues, 2 * gl_PrimitiveID + 1).xyz;
}
