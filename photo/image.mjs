// Image decoding and resampling in plain JavaScript, so that the detector stage needs
// no native module: JPEG through jpeg-js, PNG through pngjs, the JPEG's EXIF orientation
// applied (the frame cv::imread(IMREAD_COLOR) and image viewers show), and a separable
// triangle-filter resampler that widens its support when it shrinks (antialiased, as
// PIL's bilinear), so a 4000 px photo does not alias on its way down to 256 px.
import fs from 'node:fs';
import jpeg from 'jpeg-js';
import { PNG } from 'pngjs';

// Largest image accepted, in megapixels (jpeg-js refuses above its own limit too).
export const MAX_MEGAPIXELS = 100;

export class ImageError extends Error {}

// The EXIF orientation tag (1..8) of a JPEG buffer; 1 when absent or unreadable.
export function jpegOrientation(buf) {
  let p = 2;
  while (p + 4 <= buf.length && buf[p] === 0xff) {
    const marker = buf[p + 1];
    const len = buf.readUInt16BE(p + 2);
    if (marker === 0xda || marker === 0xd9) break; // start of scan: no more headers
    if (marker === 0xe1 && len >= 16 && buf.toString('latin1', p + 4, p + 10) === 'Exif\0\0') {
      const t = p + 10; // TIFF header
      const end = Math.min(buf.length, p + 2 + len);
      if (t + 8 > end) return 1;
      const le = buf.toString('latin1', t, t + 2) === 'II';
      const u16 = (o) => (le ? buf.readUInt16LE(o) : buf.readUInt16BE(o));
      const u32 = (o) => (le ? buf.readUInt32LE(o) : buf.readUInt32BE(o));
      const ifd = t + u32(t + 4);
      if (ifd + 2 > end) return 1;
      const n = u16(ifd);
      for (let i = 0; i < n; i++) {
        const e = ifd + 2 + 12 * i;
        if (e + 12 > end) return 1;
        if (u16(e) === 0x0112) {
          const o = u16(e + 8);
          return o >= 1 && o <= 8 ? o : 1;
        }
      }
      return 1;
    }
    p += 2 + len;
  }
  return 1;
}

// Turns an RGB image by an EXIF orientation into the upright frame.
export function applyOrientation(img, orientation) {
  if (orientation === 1) return img;
  const { width: w, height: h, data } = img;
  const swap = orientation >= 5;
  const W = swap ? h : w;
  const H = swap ? w : h;
  const out = new Uint8Array(W * H * 3);
  for (let y = 0; y < H; y++) {
    for (let x = 0; x < W; x++) {
      let sx;
      let sy;
      switch (orientation) {
        case 2: sx = w - 1 - x; sy = y; break;
        case 3: sx = w - 1 - x; sy = h - 1 - y; break;
        case 4: sx = x; sy = h - 1 - y; break;
        case 5: sx = y; sy = x; break;
        case 6: sx = y; sy = h - 1 - x; break;
        case 7: sx = w - 1 - y; sy = h - 1 - x; break;
        default: sx = w - 1 - y; sy = x; break; // 8
      }
      const s = 3 * (sy * w + sx);
      const d = 3 * (y * W + x);
      out[d] = data[s];
      out[d + 1] = data[s + 1];
      out[d + 2] = data[s + 2];
    }
  }
  return { width: W, height: H, data: out };
}

function rgbaToRgb(rgba, n) {
  const out = new Uint8Array(n * 3);
  for (let i = 0; i < n; i++) {
    out[3 * i] = rgba[4 * i];
    out[3 * i + 1] = rgba[4 * i + 1];
    out[3 * i + 2] = rgba[4 * i + 2];
  }
  return out;
}

// Reads a JPEG or PNG file into {width, height, data: RGB bytes row by row, orientation}.
// Throws ImageError when the file cannot be read or decoded.
export function readImage(path) {
  let buf;
  try {
    buf = fs.readFileSync(path);
  } catch (e) {
    throw new ImageError(`${path}: cannot read the file (${e.code || e.message})`);
  }
  const isJpeg = buf.length > 3 && buf[0] === 0xff && buf[1] === 0xd8 && buf[2] === 0xff;
  const isPng = buf.length > 8 && buf.toString('latin1', 1, 4) === 'PNG';
  let img;
  let orientation = 1;
  try {
    if (isJpeg) {
      const d = jpeg.decode(buf, { useTArray: true, formatAsRGBA: false, maxResolutionInMP: MAX_MEGAPIXELS, maxMemoryUsageInMB: 2048 });
      img = { width: d.width, height: d.height, data: d.data };
      // jpeg-js gives RGB for colour and grey JPEGs alike with formatAsRGBA false.
      if (img.data.length !== img.width * img.height * 3) throw new Error('unexpected channel count');
      orientation = jpegOrientation(buf);
    } else if (isPng) {
      const d = PNG.sync.read(buf); // 8-bit RGBA whatever the PNG's colour type
      if (d.width * d.height > MAX_MEGAPIXELS * 1e6) throw new Error(`larger than ${MAX_MEGAPIXELS} megapixels`);
      img = { width: d.width, height: d.height, data: rgbaToRgb(d.data, d.width * d.height) };
    } else {
      throw new ImageError(`${path}: not a JPEG or PNG file`);
    }
  } catch (e) {
    if (e instanceof ImageError) throw e;
    throw new ImageError(`${path}: cannot decode the ${isJpeg ? 'JPEG' : 'PNG'} (${e.message})`);
  }
  if (!(img.width > 0 && img.height > 0)) throw new ImageError(`${path}: the image is empty`);
  return { ...applyOrientation(img, orientation), orientation };
}

// Weights of a 1D triangle filter from n_in samples to n_out, pixel centres at i + 0.5.
function resampleTaps(nIn, nOut) {
  const scale = nOut / nIn;
  const support = scale < 1 ? 1 / scale : 1; // half-width in input pixels
  const taps = [];
  for (let o = 0; o < nOut; o++) {
    const centre = (o + 0.5) / scale;
    const lo = Math.max(0, Math.floor(centre - support));
    const hi = Math.min(nIn - 1, Math.ceil(centre + support));
    const idx = [];
    const wts = [];
    let sum = 0;
    for (let i = lo; i <= hi; i++) {
      const w = 1 - Math.abs(i + 0.5 - centre) / support;
      if (w > 0) {
        idx.push(i);
        wts.push(w);
        sum += w;
      }
    }
    if (sum === 0) { // cannot happen with support >= 1, kept as a guard
      idx.push(Math.min(nIn - 1, Math.max(0, Math.floor(centre))));
      wts.push(1);
      sum = 1;
    }
    taps.push({ idx, wts: wts.map((w) => w / sum) });
  }
  return taps;
}

// Resizes RGB bytes to outW x outH; returns float RGB (0..255) as a Float32Array.
export function resizeRgb(img, outW, outH) {
  const { width: w, height: h, data } = img;
  const tx = resampleTaps(w, outW);
  const ty = resampleTaps(h, outH);
  const mid = new Float32Array(h * outW * 3);
  for (let y = 0; y < h; y++) {
    const row = y * w * 3;
    for (let x = 0; x < outW; x++) {
      const { idx, wts } = tx[x];
      let r = 0;
      let g = 0;
      let b = 0;
      for (let k = 0; k < idx.length; k++) {
        const s = row + 3 * idx[k];
        r += wts[k] * data[s];
        g += wts[k] * data[s + 1];
        b += wts[k] * data[s + 2];
      }
      const d = 3 * (y * outW + x);
      mid[d] = r;
      mid[d + 1] = g;
      mid[d + 2] = b;
    }
  }
  const out = new Float32Array(outH * outW * 3);
  for (let y = 0; y < outH; y++) {
    const { idx, wts } = ty[y];
    for (let x = 0; x < outW; x++) {
      let r = 0;
      let g = 0;
      let b = 0;
      for (let k = 0; k < idx.length; k++) {
        const s = 3 * (idx[k] * outW + x);
        r += wts[k] * mid[s];
        g += wts[k] * mid[s + 1];
        b += wts[k] * mid[s + 2];
      }
      const d = 3 * (y * outW + x);
      out[d] = r;
      out[d + 1] = g;
      out[d + 2] = b;
    }
  }
  return out;
}
