// The page's colour maps: turbo for disparity and relief height, blue-to-red for wire tension, the charts' wire colours.

// Turbo (Mikhailov 2019), polynomial approximation: t in [0, 1] -> [r, g, b] in [0, 1].
function turbo(t) {
  const x = Math.min(1, Math.max(0, t));
  const r = 0.13572138 + x * (4.61539260 + x * (-42.66032258 + x * (132.13108234 + x * (-152.94239396 + x * 59.28637943))));
  const g = 0.09140261 + x * (2.19418839 + x * (4.84296658 + x * (-14.18503333 + x * (4.27729857 + x * 2.82956604))));
  const b = 0.10667330 + x * (12.64194608 + x * (-60.58204836 + x * (110.36276771 + x * (-89.90310912 + x * 27.34824973))));
  return [Math.min(1, Math.max(0, r)), Math.min(1, Math.max(0, g)), Math.min(1, Math.max(0, b))];
}
// Disparity code v (0..255) -> RGBA bytes; v = 0 (no disparity) is black.
export const DISPARITY_RGBA = new Uint8ClampedArray(256 * 4);
// Relief height share (256 steps) -> RGB in [0, 1] for the mesh's vertex colours.
export const HEIGHT_RGB = new Float32Array(256 * 3);
for (let v = 0; v < 256; ++v) {
  const c = turbo(v / 255);
  DISPARITY_RGBA.set(v === 0 ? [0, 0, 0, 255] : [c[0] * 255, c[1] * 255, c[2] * 255, 255], v * 4);
  HEIGHT_RGB.set(c, v * 3);
}

// Wire tension -> three.js colour (RGB in [0, 1]): blue at tension_min_n, red at tension_max_n.
export function tensionRgb(tension_n, min_n, max_n) {
  const t = Math.min(1, Math.max(0, (tension_n - min_n) / Math.max(1e-9, max_n - min_n)));
  return [0.35 + 0.65 * t, 0.65 * (1 - t) + 0.25 * t, 1.0 * (1 - t) + 0.2 * t];
}

export const WIRE_CHART_COLOURS = ['#5fb3ff', '#f0685f', '#58c47c', '#e6b450', '#c792ea', '#4dd0e1', '#ff9e64', '#a3be8c'];
