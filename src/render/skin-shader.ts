/**
 * GLSL of the skin material, patched into three's MeshStandardMaterial with onBeforeCompile: expression
 * wrinkles (height maps blended by per-region weights, normal from the blended height's gradient, the
 * creases a little darker), albedo detail (redness, mottling), the detail map's roughness, a tiling
 * pore normal map, and wrap lighting with a red-shifted wrap as a cheap subsurface-scattering stand-in.
 */
import { ShaderChunk } from 'three';

/** Declarations added after `#include <common>` of the fragment shader. */
export const SKIN_FRAGMENT_PARS = /* glsl */ `
uniform sampler2D emoWrinkles;
uniform vec2 emoSplit;
uniform vec4 emoWA_L;
uniform vec4 emoWA_R;
uniform vec4 emoWB_L;
uniform vec4 emoWB_R;
uniform float emoTexel;
uniform float emoSlope;
uniform float emoCavity;
uniform vec3 emoRedTint;
uniform float emoMottle;
uniform vec3 emoWrap;

float emoHeight( vec2 uv, vec4 w ) {
	return dot( texture2D( emoWrinkles, uv ) * 2.0 - 1.0, w );
}
`;

/**
 * After `#include <color_fragment>`: the detail map (bound as the roughness map, so `vRoughnessMapUv` is
 * the window uv) tints and mottles the albedo; the blended wrinkle height and its gradient (central
 * differences one texel apart, in slope per metre) are computed once for the normal and the cavity.
 */
export const SKIN_COLOR_FRAGMENT = /* glsl */ `
vec4 emoDetail = texture2D( roughnessMap, vRoughnessMapUv );
float emoLeft = smoothstep( 0.47, 0.53, vRoughnessMapUv.x );
vec4 emoWA = mix( emoWA_R, emoWA_L, emoLeft );
vec4 emoWB = mix( emoWB_R, emoWB_L, emoLeft );
// Shared channels: R is the forehead above emoSplit.x and the chin below; G the glabella near the
// midline and the eye creases beyond |u − 0.5| = emoSplit.y.
vec4 emoW = vec4(
	vRoughnessMapUv.y < emoSplit.x ? emoWA.x : emoWB.y,
	abs( vRoughnessMapUv.x - 0.5 ) < emoSplit.y ? emoWA.y : emoWB.x,
	emoWA.z, emoWA.w );
vec2 emoGrad = vec2( 0.0 );
float emoH = 0.0;
if ( dot( emoWA_L + emoWA_R + emoWB_L + emoWB_R, vec4( 1.0 ) ) > 0.0 ) {
	vec2 emoE = vec2( emoTexel, 0.0 );
	float emoHl = emoHeight( vRoughnessMapUv - emoE.xy, emoW );
	float emoHr = emoHeight( vRoughnessMapUv + emoE.xy, emoW );
	float emoHd = emoHeight( vRoughnessMapUv - emoE.yx, emoW );
	float emoHu = emoHeight( vRoughnessMapUv + emoE.yx, emoW );
	emoGrad = vec2( emoHr - emoHl, emoHu - emoHd ) * emoSlope;
	emoH = 0.25 * ( emoHl + emoHr + emoHd + emoHu );
}
diffuseColor.rgb *= mix( vec3( 1.0 ), emoRedTint, emoDetail.r );
diffuseColor.rgb *= 1.0 + emoMottle * ( emoDetail.b - 0.5 );
diffuseColor.rgb *= 1.0 - emoCavity * saturate( - emoH );
`;

/** The wrinkle slope joins the pore normal in tangent space (before `normal = normalize( tbn * mapN )`). */
export const SKIN_NORMAL_HOOK = 'mapN.xy *= normalScale;';
export const SKIN_NORMAL_FRAGMENT = /* glsl */ `
mapN.xy *= normalScale;
mapN.xy -= emoGrad;
`;

/** The direct diffuse term of three's physical lighting, and the wrapped one that replaces it. */
const DIFFUSE_LINE = 'reflectedLight.directDiffuse += irradiance * diffuseBRDF * ( 1.0 - F );';
const WRAPPED_DIFFUSE = /* glsl */ `
	float emoNdl = dot( geometryNormal, directLight.direction );
	vec3 emoWrapped = saturate( ( vec3( emoNdl ) + emoWrap ) / ( 1.0 + emoWrap ) );
	reflectedLight.directDiffuse += emoWrapped * directLight.color * diffuseBRDF * ( 1.0 - F );
`;

/**
 * three's `lights_physical_pars_fragment` with the direct diffuse wrapped per colour channel (light
 * reaches past the terminator, red furthest), as skin scatters it.
 * @throws Error when this three version's chunk lacks the line it replaces
 */
export function wrappedLightsChunk(): string {
  const chunk = ShaderChunk.lights_physical_pars_fragment;
  if (!chunk.includes(DIFFUSE_LINE))
    throw new Error('three lights_physical_pars_fragment changed: cannot patch the skin wrap lighting');
  return chunk.replace(DIFFUSE_LINE, WRAPPED_DIFFUSE);
}
