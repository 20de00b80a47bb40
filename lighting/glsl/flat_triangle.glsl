// Flat shading's geometry stage: each triangle passes unchanged, every corner carrying the
// colours its face was lit with once, so that all of a face's fragments get exactly those.
// MESHLIT_TWO_SIDED: the back side's colour as well (the fragment picks by its facing).
layout(triangles) in;
layout(triangle_strip, max_vertices = 3) out;

in vec4 vertexVCVSOutput[];
out vec4 vertexVCGSOutput;
flat out vec4 meshlitColourFrontGSOutput;
#ifdef MESHLIT_TWO_SIDED
flat out vec4 meshlitColourBackGSOutput;
void meshlitEmitTriangle(vec4 front, vec4 back) {
#else
void meshlitEmitTriangle(vec4 front) {
#endif
  for (int i = 0; i < 3; i++) {
    gl_Position = gl_in[i].gl_Position;
    vertexVCGSOutput = vertexVCVSOutput[i];
    meshlitColourFrontGSOutput = front;
#ifdef MESHLIT_TWO_SIDED
    meshlitColourBackGSOutput = back;
#endif
    EmitVertex();
  }
  EndPrimitive();
}
