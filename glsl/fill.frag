#version 460
// A fill's cover pass (and, with colour writes off, its stencil pass): its premultiplied
// colour wherever the stencil test lets a sample through.

layout(location = 0) flat in vec4 v_color;
layout(location = 0) out vec4 out_color;

void main()
{
    out_color = vec4(v_color.rgb * v_color.a, v_color.a);
}
