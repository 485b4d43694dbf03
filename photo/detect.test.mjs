// node --test photo/   (needs make photo-deps; the real-data checks skip without ../shared)
import test from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { execFileSync, spawnSync } from 'node:child_process';
import { fileURLToPath } from 'node:url';
import { PNG } from 'pngjs';
import { jpegOrientation, applyOrientation, resizeRgb, readImage, ImageError } from './image.mjs';
import { nmsPerClass, iou } from './detector.mjs';
import { oks, pck } from './metrics.mjs';

const here = path.dirname(fileURLToPath(import.meta.url));
const DATA = process.env.DATA || path.resolve(here, '..', '..', 'shared', 'data');
const COCO = path.join(DATA, 'coco-keypoints');
const haveData = fs.existsSync(path.join(COCO, 'test_coco.json'));
const CLI = path.join(here, 'detect.mjs');
const tmp = fs.mkdtempSync(path.join(os.tmpdir(), 'holistic-detect-'));
process.on('exit', () => fs.rmSync(tmp, { recursive: true, force: true }));

// A JPEG with an EXIF APP1 segment (orientation tag only) spliced in after SOI.
function withOrientation(jpegBytes, orientation, littleEndian) {
  const tiff = Buffer.alloc(8 + 2 + 12 + 4);
  if (littleEndian) {
    tiff.write('II', 0, 'latin1');
    tiff.writeUInt16LE(42, 2);
    tiff.writeUInt32LE(8, 4);
    tiff.writeUInt16LE(1, 8);
    tiff.writeUInt16LE(0x0112, 10);
    tiff.writeUInt16LE(3, 12);
    tiff.writeUInt32LE(1, 14);
    tiff.writeUInt16LE(orientation, 18);
  } else {
    tiff.write('MM', 0, 'latin1');
    tiff.writeUInt16BE(42, 2);
    tiff.writeUInt32BE(8, 4);
    tiff.writeUInt16BE(1, 8);
    tiff.writeUInt16BE(0x0112, 10);
    tiff.writeUInt16BE(3, 12);
    tiff.writeUInt32BE(1, 14);
    tiff.writeUInt16BE(orientation, 18);
  }
  const body = Buffer.concat([Buffer.from('Exif\0\0', 'latin1'), tiff]);
  const head = Buffer.from([0xff, 0xe1, 0, 0]);
  head.writeUInt16BE(body.length + 2, 2);
  return Buffer.concat([jpegBytes.subarray(0, 2), head, body, jpegBytes.subarray(2)]);
}

test('EXIF orientation is read in both byte orders and absent means 1', () => {
  const soi = Buffer.from([0xff, 0xd8, 0xff, 0xdb, 0, 2]);
  assert.equal(jpegOrientation(withOrientation(soi, 6, true)), 6);
  assert.equal(jpegOrientation(withOrientation(soi, 8, false)), 8);
  assert.equal(jpegOrientation(soi), 1);
  assert.equal(jpegOrientation(withOrientation(soi, 9, true)), 1); // out of range
});

test('orientations turn a 3 x 2 image as EXIF defines them', () => {
  // Pixel values 0..5 row by row: 0 1 2 / 3 4 5 (every channel the same).
  const img = { width: 3, height: 2, data: Uint8Array.from([0, 1, 2, 3, 4, 5].flatMap((v) => [v, v, v])) };
  const grey = (o) => Array.from(o.data.filter((_, i) => i % 3 === 0));
  assert.deepEqual(grey(applyOrientation(img, 2)), [2, 1, 0, 5, 4, 3]);
  assert.deepEqual(grey(applyOrientation(img, 3)), [5, 4, 3, 2, 1, 0]);
  const r6 = applyOrientation(img, 6); // 90 degrees clockwise to display
  assert.deepEqual([r6.width, r6.height], [2, 3]);
  assert.deepEqual(grey(r6), [3, 0, 4, 1, 5, 2]);
  assert.deepEqual(grey(applyOrientation(img, 8)), [2, 5, 1, 4, 0, 3]);
  assert.deepEqual(grey(applyOrientation(applyOrientation(img, 6), 8)), grey(img));
});

test('resizing keeps a flat image flat and an unchanged size unchanged', () => {
  const flat = { width: 37, height: 23, data: new Uint8Array(37 * 23 * 3).fill(200) };
  for (const [w, h] of [[5, 4], [64, 64], [37, 23]]) {
    for (const v of resizeRgb(flat, w, h)) assert.ok(Math.abs(v - 200) < 1e-3);
  }
  const ramp = { width: 4, height: 1, data: Uint8Array.from([0, 10, 20, 30].flatMap((v) => [v, v, v])) };
  assert.deepEqual(Array.from(resizeRgb(ramp, 4, 1)).filter((_, i) => i % 3 === 0), [0, 10, 20, 30]);
  // Halving: a triangle of half-width 2 input pixels about centres 1.0 and 3.0, weights
  // 1/4, 3/4, 3/4, 1/4 at distances 1.5, 0.5, 0.5, 1.5, renormalised where the edge cuts:
  // (0.75 * 0 + 0.75 * 10 + 0.25 * 20) / 1.75 and (0.25 * 10 + 0.75 * 20 + 0.75 * 30) / 1.75.
  const half = Array.from(resizeRgb(ramp, 2, 1)).filter((_, i) => i % 3 === 0);
  assert.ok(Math.abs(half[0] - 12.5 / 1.75) < 1e-4 && Math.abs(half[1] - 40 / 1.75) < 1e-4, `${half}`);
});

test('NMS drops an overlapping box of the same class only', () => {
  const a = { bbox: [0, 0, 10, 10], class: 'chair', score: 0.9 };
  const b = { bbox: [1, 1, 11, 11], class: 'chair', score: 0.8 }; // IoU 81/119 = 0.68
  const c = { bbox: [1, 1, 11, 11], class: 'couch', score: 0.7 };
  const d = { bbox: [20, 20, 30, 30], class: 'chair', score: 0.6 };
  assert.ok(Math.abs(iou(a.bbox, b.bbox) - 81 / 119) < 1e-12);
  assert.deepEqual(nmsPerClass([d, b, c, a]), [a, c, d]);
});

test('OKS and PCK follow COCO by hand computation', () => {
  const kp = [];
  for (let k = 0; k < 17; k++) kp.push(10 * k, 5 * k, k < 2 ? 2 : 0); // nose and left eye labelled
  const ann = { keypoints: kp, area: 400, bbox: [0, 0, 30, 40] };
  const exact = Array.from({ length: 17 }, (_, k) => [10 * k, 5 * k, 1]);
  assert.ok(Math.abs(oks(ann, exact) - 1) < 1e-12);
  const off = exact.map((p) => [...p]);
  off[0][0] += 4; // nose 4 px off: exp(-16 / (2 * 400 * (2 * 0.026)^2))
  const e0 = Math.exp(-16 / (2 * 400 * (2 * 0.026) ** 2));
  assert.ok(Math.abs(oks(ann, off) - (e0 + 1) / 2) < 1e-12);
  off[1][1] += 11; // 11 px > 0.2 * 50 px: the left eye fails PCK, the nose passes
  assert.equal(pck(ann, off), 0.5);
});

test('bad input: exit 2 with the reason on stderr, nothing on stdout', () => {
  const notImage = path.join(tmp, 'x.jpg');
  fs.writeFileSync(notImage, 'hello');
  const cut = path.join(tmp, 'cut.jpg');
  fs.writeFileSync(cut, Buffer.from([0xff, 0xd8, 0xff, 0xe0, 0, 16, 1, 2, 3]));
  for (const [args, msg] of [
    [[path.join(tmp, 'missing.jpg')], /cannot read the file/],
    [[notImage], /not a JPEG or PNG/],
    [[cut], /cannot decode the JPEG/],
    [[], /no image given/],
    [['a.jpg', '--bogus'], /unknown option/],
    [['a.jpg', '--objects-min-score', 'x'], /a score in \[0, 1\]/],
  ]) {
    const r = spawnSync(process.execPath, [CLI, ...args], { encoding: 'utf8' });
    assert.equal(r.status, 2, `${args}: ${r.stderr}`);
    assert.match(r.stderr, msg);
    assert.equal(r.stdout, '');
  }
  assert.throws(() => readImage(notImage), ImageError);
});

test('real photo: the person, the same output twice, PNG and rotated JPEG', { skip: !haveData && `no ${COCO}` }, () => {
  const jpg = path.join(COCO, '000000000785.jpg');
  const ann = JSON.parse(fs.readFileSync(path.join(COCO, 'test_coco.json'), 'utf8')).annotations.find((a) => a.image_id === 785);
  const run = (f, ...a) => JSON.parse(execFileSync(process.execPath, [CLI, f, ...a], { encoding: 'utf8' }));
  const first = run(jpg);
  const second = run(jpg);
  assert.deepEqual(Object.keys(first), ['width', 'height', 'orientation', 'objects', 'people', 'models', 'ms']);
  assert.deepEqual([first.width, first.height, first.orientation], [640, 425, 1]);
  delete first.ms;
  delete second.ms;
  assert.equal(JSON.stringify(first), JSON.stringify(second));
  assert.ok(first.people.length >= 1);
  const best = Math.max(...first.people.map((p) => oks(ann, p.keypoints)));
  assert.ok(best > 0.8, `OKS ${best}`); // a skier in full view: 0.95 measured
  for (const p of first.people) assert.equal(p.keypoints.length, 17);
  assert.ok(first.objects.some((o) => o.class === 'person' && iou(o.bbox, [ann.bbox[0], ann.bbox[1], ann.bbox[0] + ann.bbox[2], ann.bbox[1] + ann.bbox[3]]) >= 0.5));

  // The same pixels as PNG give the same detections.
  const img = readImage(jpg);
  const png = new PNG({ width: img.width, height: img.height });
  for (let i = 0; i < img.width * img.height; i++) {
    png.data.set([img.data[3 * i], img.data[3 * i + 1], img.data[3 * i + 2], 255], 4 * i);
  }
  const pngPath = path.join(tmp, 'same.png');
  fs.writeFileSync(pngPath, PNG.sync.write(png));
  const fromPng = run(pngPath, '--no-objects');
  assert.deepEqual(fromPng.people, first.people);

  // Orientation 6 (turn 90 degrees clockwise to display): the frame is 425 x 640 and
  // the skier, upright in the stored pixels, lies on his side.
  const rotated = path.join(tmp, 'rotated.jpg');
  fs.writeFileSync(rotated, withOrientation(fs.readFileSync(jpg), 6, false));
  const r = run(rotated, '--no-objects');
  assert.deepEqual([r.width, r.height, r.orientation], [425, 640, 6]);
  const top = r.people[0];
  assert.ok(top.bbox[2] - top.bbox[0] > top.bbox[3] - top.bbox[1], JSON.stringify(top.bbox));
  // Its nose, at (x, y) upright, is at (h - y, x) in the turned frame (continuous pixel
  // coordinates), within 2 % of 640 px.
  const nose = first.people.reduce((a, b) => (oks(ann, a.keypoints) > oks(ann, b.keypoints) ? a : b)).keypoints[0];
  const turnedNose = r.people.map((p) => p.keypoints[0]).sort((a, b) => Math.hypot(a[0] - (425 - nose[1]), a[1] - nose[0]) - Math.hypot(b[0] - (425 - nose[1]), b[1] - nose[0]))[0];
  assert.ok(Math.hypot(turnedNose[0] - (425 - nose[1]), turnedNose[1] - nose[0]) < 13, JSON.stringify([nose, turnedNose]));
});
