// The images panel: the left camera image and the colour disparity map on 2D canvases, and the frame's line under them.
import { DISPARITY_RGBA } from './colours.js';
import { ui } from './dom.js';

const imageBuffers = new Map();  // canvas -> ImageData, reused while the size is unchanged
function imageDataFor(canvas, width, height) {
  let image = imageBuffers.get(canvas);
  if (!image || image.width !== width || image.height !== height) {
    canvas.width = width;
    canvas.height = height;
    image = canvas.getContext('2d').createImageData(width, height);
    imageBuffers.set(canvas, image);
  }
  return image;
}

export function drawImages(frame) {
  const w = frame.imageWidth, h = frame.imageHeight;
  if (w === 0 || h === 0) return;
  const left = imageDataFor(ui.leftImage, w, h), leftRgba = left.data;
  const disparity = imageDataFor(ui.disparityImage, w, h), disparityRgba = disparity.data;
  for (let p = 0, o = 0; p < w * h; ++p, o += 4) {
    const g = frame.hasImage ? frame.left[p] : 0;
    leftRgba[o] = g; leftRgba[o + 1] = g; leftRgba[o + 2] = g; leftRgba[o + 3] = 255;
    const c = frame.disparity[p] * 4;
    disparityRgba[o] = DISPARITY_RGBA[c]; disparityRgba[o + 1] = DISPARITY_RGBA[c + 1];
    disparityRgba[o + 2] = DISPARITY_RGBA[c + 2]; disparityRgba[o + 3] = 255;
  }
  ui.leftImage.getContext('2d').putImageData(left, 0, 0);
  ui.disparityImage.getContext('2d').putImageData(disparity, 0, 0);
  const imageNote = frame.hasImage ? '' : ' (recorded without images)';
  ui.frameInfo.textContent = `frame ${frame.index} at ${frame.capture_s.toFixed(2)} s: ${w}×${h} image${imageNote}, ` +
    `${frame.columns}×${frame.rows} relief at ${frame.spacing_mm.toFixed(2)} mm, disparity ${frame.disparityPerUnit_px.toFixed(3)} px per level`;
}
