// The bas-relief in 3D: the frame's height grid as a three.js mesh, coloured by height or textured with the camera image.
import { HEIGHT_RGB } from './colours.js';
import { NO_SURFACE } from './protocol.js';

// A mesh (hidden until the first frame) whose attributes are reallocated only when the grid size changes.
export function createReliefMesh() {
  const geometry = new THREE.BufferGeometry();
  const heightMaterial = new THREE.MeshLambertMaterial({ vertexColors: THREE.VertexColors, side: THREE.DoubleSide });
  const imageMaterial = new THREE.MeshLambertMaterial({ color: 0xffffff, side: THREE.DoubleSide });
  const mesh = new THREE.Mesh(geometry, heightMaterial);
  mesh.visible = false;
  let grid = null;  // {columns, rows, spacing_mm, imageWidth, imageHeight, positions, normals, colours, uvs, index, triangleIndices}
  let imageTexture = null;
  let shownHasImage = false;  // the frame on the mesh carries a camera image

  function allocateGrid(frame) {
    const columns = frame.columns, rows = frame.rows, points = columns * rows;
    const cells = (columns - 1) * (rows - 1);
    const IndexArray = points > 65535 ? Uint32Array : Uint16Array;
    grid = {
      columns, rows, spacing_mm: NaN, imageWidth: -1, imageHeight: -1,
      positions: new THREE.BufferAttribute(new Float32Array(points * 3), 3).setUsage(THREE.DynamicDrawUsage),
      normals: new THREE.BufferAttribute(new Float32Array(points * 3), 3).setUsage(THREE.DynamicDrawUsage),
      colours: new THREE.BufferAttribute(new Float32Array(points * 3), 3).setUsage(THREE.DynamicDrawUsage),
      uvs: new THREE.BufferAttribute(new Float32Array(points * 2), 2),
      index: new THREE.BufferAttribute(new IndexArray(cells * 6), 1).setUsage(THREE.DynamicDrawUsage),
      triangleIndices: 0,
    };
    geometry.setAttribute('position', grid.positions);
    geometry.setAttribute('normal', grid.normals);
    geometry.setAttribute('color', grid.colours);
    geometry.setAttribute('uv', grid.uvs);
    geometry.setIndex(grid.index);
  }

  // x, y of every grid point (they change only with the spacing).
  function layGrid(frame) {
    const p = grid.positions.array;
    for (let j = 0; j < grid.rows; ++j) {
      for (let i = 0; i < grid.columns; ++i) {
        const k = (j * grid.columns + i) * 3;
        p[k] = i * frame.spacing_mm;
        p[k + 1] = (grid.rows - 1 - j) * frame.spacing_mm;
      }
    }
    grid.spacing_mm = frame.spacing_mm;
  }

  // Texture coordinates: grid point (i, j) samples the image at the same place (both are the
  // same view, downsampled by their own steps).
  function layTextureCoordinates(frame) {
    const uv = grid.uvs.array;
    const w = frame.imageWidth, h = frame.imageHeight;
    const stepX = w / grid.columns, stepY = h / grid.rows;
    for (let j = 0; j < grid.rows; ++j) {
      for (let i = 0; i < grid.columns; ++i) {
        const k = (j * grid.columns + i) * 2;
        uv[k] = (i * stepX + 0.5) / w;
        uv[k + 1] = (j * stepY + 0.5) / h;
      }
    }
    grid.uvs.needsUpdate = true;
    grid.imageWidth = w;
    grid.imageHeight = h;
  }

  function updateTexture(frame) {
    const w = frame.imageWidth, h = frame.imageHeight;
    if (!frame.hasImage || w === 0 || h === 0) return false;
    if (!imageTexture || imageTexture.image.width !== w || imageTexture.image.height !== h) {
      if (imageTexture) imageTexture.dispose();
      imageTexture = new THREE.DataTexture(new Uint8Array(w * h), w, h, THREE.LuminanceFormat);
      imageTexture.magFilter = THREE.LinearFilter;
      imageTexture.minFilter = THREE.LinearFilter;
      imageMaterial.map = imageTexture;
      imageMaterial.needsUpdate = true;
    }
    imageTexture.image.data.set(frame.left);
    imageTexture.needsUpdate = true;
    return true;
  }

  // Heights, colours and normals of every grid point.
  function layHeights(frame, reliefHeight_mm) {
    const columns = grid.columns, rows = grid.rows, q = frame.heights, unit_mm = frame.heightPerUnit_mm;
    const p = grid.positions.array, n = grid.normals.array, c = grid.colours.array;
    const colourScale = 255 / Math.max(1e-6, reliefHeight_mm);
    for (let k = 0; k < columns * rows; ++k) {
      const valid = q[k] !== NO_SURFACE;
      const z_mm = valid ? q[k] * unit_mm : 0;
      p[k * 3 + 2] = z_mm;
      const shade = valid ? Math.min(255, Math.max(0, Math.round(z_mm * colourScale))) * 3 : 0;
      c[k * 3] = HEIGHT_RGB[shade]; c[k * 3 + 1] = HEIGHT_RGB[shade + 1]; c[k * 3 + 2] = HEIGHT_RGB[shade + 2];
    }
    // Normals from central differences over the neighbours with a surface (a missing one, or
    // one past the edge, counts at the point's own height).
    const s2 = 2 * frame.spacing_mm;
    const zAt = (k, neighbour) => (q[neighbour] === NO_SURFACE ? p[k * 3 + 2] : p[neighbour * 3 + 2]);
    for (let j = 0; j < rows; ++j) {
      for (let i = 0; i < columns; ++i) {
        const k = j * columns + i;
        const right = i + 1 < columns ? zAt(k, k + 1) : p[k * 3 + 2];
        const left = i > 0 ? zAt(k, k - 1) : p[k * 3 + 2];
        const up = j > 0 ? zAt(k, k - columns) : p[k * 3 + 2];  // row j - 1 lies higher in y
        const down = j + 1 < rows ? zAt(k, k + columns) : p[k * 3 + 2];
        const dzdx = (right - left) / s2, dzdy = (up - down) / s2;
        const inv = 1 / Math.sqrt(dzdx * dzdx + dzdy * dzdy + 1);
        n[k * 3] = -dzdx * inv; n[k * 3 + 1] = -dzdy * inv; n[k * 3 + 2] = inv;
      }
    }
  }

  // Two triangles per cell whose four corners have a surface, split along the top-left ->
  // bottom-right diagonal, counter-clockwise seen from +z (docs/relief.md).
  function layTriangles(frame) {
    const columns = grid.columns, rows = grid.rows, q = frame.heights, index = grid.index.array;
    let m = 0;
    for (let j = 0; j + 1 < rows; ++j) {
      for (let i = 0; i + 1 < columns; ++i) {
        const tl = j * columns + i, tr = tl + 1, bl = tl + columns, br = bl + 1;
        if (q[tl] === NO_SURFACE || q[tr] === NO_SURFACE || q[bl] === NO_SURFACE || q[br] === NO_SURFACE) continue;
        index[m++] = tl; index[m++] = br; index[m++] = tr;
        index[m++] = tl; index[m++] = bl; index[m++] = br;
      }
    }
    if (m < grid.triangleIndices) index.fill(0, m, grid.triangleIndices);  // nothing stale past the draw range
    grid.triangleIndices = m;
    geometry.setDrawRange(0, m);
  }

  // Puts a frame on the mesh; textured: with the camera image when the frame has one.
  function showFrame(frame, reliefHeight_mm, textured) {
    if (!grid || grid.columns !== frame.columns || grid.rows !== frame.rows) allocateGrid(frame);
    if (grid.spacing_mm !== frame.spacing_mm) layGrid(frame);
    if (grid.imageWidth !== frame.imageWidth || grid.imageHeight !== frame.imageHeight) layTextureCoordinates(frame);
    layHeights(frame, reliefHeight_mm);
    layTriangles(frame);
    grid.positions.needsUpdate = true;
    grid.normals.needsUpdate = true;
    grid.colours.needsUpdate = true;
    grid.index.needsUpdate = true;
    geometry.computeBoundingSphere();
    const hasTexture = updateTexture(frame);
    shownHasImage = frame.hasImage;
    mesh.material = textured && hasTexture ? imageMaterial : heightMaterial;
    mesh.visible = true;
  }

  function setTextured(textured) {
    mesh.material = textured && imageTexture && shownHasImage ? imageMaterial : heightMaterial;
  }

  return { mesh, showFrame, setTextured };
}
