// What the stroke renderer does with a sample, shared by the compute pass that evaluates
// samples for it (eval.comp, OUTPUT_STROKE) and the vertex stage that evaluates them itself
// (stroke.vert, EVAL_IN_VERTEX), so both paths place every sample on the same bits.
#ifndef VKCURVES_STROKE_GLSL
#define VKCURVES_STROKE_GLSL

// A world point in pixels (x right, y down from the top-left corner) and its depth in the
// view volume (0..1 inside it).
vec3 pixel_from_world(mat4 clip_from_world, vec2 viewport, vec4 p)
{
    vec4 clip = clip_from_world * p;
    vec3 ndc = clip.xyz / clip.w;
    return vec3((ndc.xy * 0.5 + 0.5) * viewport, ndc.z);
}

#endif
