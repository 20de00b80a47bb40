// Flat shading's per-face values, stored per drawn triangle (the geometry stage's
// gl_PrimitiveIDIn and the fragment's gl_PrimitiveID count triangles, and every triangle of a
// polygon's fan holds the polygon's values), two texels each: texel 2t is the face normal in
// model coordinates; texel 2t + 1 is read by face_centroid.glsl.
uniform samplerBuffer meshlitFaceValues;

vec3 meshlitFaceNormal(int triangle) {
  return texelFetch(meshlitFaceValues, 2 * triangle).xyz;
}
