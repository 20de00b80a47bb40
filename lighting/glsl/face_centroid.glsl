// The offset from the polygon's first vertex to its centroid, in model coordinates: small, so
// single precision keeps it where the mesh is far from the origin (the vertex itself goes
// through VTK's matrices with their shift and scale). Only scenes whose terms read the lit
// point (point lights, highlights) fetch it.
vec3 meshlitFaceCentroidOffset(int triangle) {
  return texelFetch(meshlitFaceValues, 2 * triangle + 1).xyz;
}
