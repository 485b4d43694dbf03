#!/usr/bin/env node
// Measures the detector stage on the project's real data (../shared/data beside the
// repository, or DATA=folder):
//   pose     MoveNet MultiPose on the 4 COCO photos of coco-keypoints/: per annotated
//            person (num_keypoints > 0) the detected person of best OKS; OKS (COCO's
//            formula, its sigmas, the annotation's area) and PCK@0.2 (a labelled keypoint
//            within 0.2 x the person's bbox diagonal), then the means;
//   objects  recall at IoU >= 0.5 on the 3 Total3D photos against detections.json,
//            class-agnostic and through the COCO -> NYU class map, one-to-one matching;
//   time     per image and model with the models loaded, and the whole CLI per image.
// Usage: node photo/measure.mjs [--variants] [--json FILE]
//   --variants also scores the input variants the defaults were chosen from.
import fs from 'node:fs';
import path from 'node:path';
import { execFileSync } from 'node:child_process';
import { fileURLToPath } from 'node:url';
import { readImage } from './image.mjs';
import * as D from './detector.mjs';
import { oks, pck, recall } from './metrics.mjs';

const here = path.dirname(fileURLToPath(import.meta.url));
const DATA = process.env.DATA || path.resolve(here, '..', '..', 'shared', 'data');
const args = process.argv.slice(2);
const variants = args.includes('--variants');
const jsonOut = args.includes('--json') ? args[args.indexOf('--json') + 1] : null;
const out = (s = '') => process.stdout.write(`${s}\n`);

function poseScores(coco, peopleByImage) {
  const rows = [];
  for (const ann of coco.annotations) {
    if (!(ann.num_keypoints > 0)) continue;
    const dets = peopleByImage.get(ann.image_id) || [];
    let best = null;
    let bestOks = -1;
    for (const d of dets) {
      const o = oks(ann, d.keypoints);
      if (o > bestOks) { bestOks = o; best = d; }
    }
    rows.push({
      image: ann.image_id, ann: ann.id, num_keypoints: ann.num_keypoints, area: ann.area,
      oks: best ? bestOks : 0, pck: best ? pck(ann, best.keypoints) : 0, pck_visible: best ? pck(ann, best.keypoints, 2) : 0,
    });
  }
  const mean = (k) => rows.reduce((s, r) => s + r[k], 0) / rows.length;
  return { rows, oks: mean('oks'), pck: mean('pck'), pck_visible: mean('pck_visible') };
}

async function timed(f) {
  const t = performance.now();
  const r = await f();
  return [r, performance.now() - t];
}

async function main() {
  const cocoDir = path.join(DATA, 'coco-keypoints');
  const t3dDir = path.join(DATA, 'total3d-demo');
  if (!fs.existsSync(cocoDir) || !fs.existsSync(t3dDir)) {
    process.stderr.write(`measure: ${DATA} has no coco-keypoints/ or total3d-demo/ (set DATA)\n`);
    return 2;
  }
  const report = { node: process.version, loadMs: {}, pose: {}, objects: {}, timeMs: {}, cli: {} };
  const models = {};
  for (const name of ['movenet-multipose', 'centernet', 'nanodet']) {
    const [m, ms] = await timed(() => D.loadModel(name));
    models[name] = m;
    report.loadMs[name] = Math.round(ms);
  }
  out(`node ${process.version}, tfjs wasm single thread; model load ms: ${JSON.stringify(report.loadMs)}`);

  // Warm-up: the first inference of each model compiles its kernels.
  const warm = readImage(path.join(t3dDir, '1', 'img.jpg'));
  await D.detectPeople(models['movenet-multipose'], warm);
  await D.detectObjects(models.centernet, warm);
  await D.detectObjects(models.nanodet, warm);

  // ---- Pose
  const coco = JSON.parse(fs.readFileSync(path.join(cocoDir, 'test_coco.json'), 'utf8'));
  const cocoImages = coco.images.map((im) => ({ ...im, img: readImage(path.join(cocoDir, im.file_name)) }));
  const poseConfigs = [{ label: `pad32, long side ${D.MOVENET_LONG_SIDE} (default)`, opts: {} }];
  if (variants) {
    for (const longSide of [192, 256, 320, 384, 448, 512]) {
      poseConfigs.push({ label: `pad32, long side ${longSide}`, opts: { longSide } });
      poseConfigs.push({ label: `square ${longSide}`, opts: { longSide, square: true } });
    }
  }
  for (const cfg of poseConfigs) {
    const byImage = new Map();
    const times = [];
    for (const im of cocoImages) {
      const [people, ms] = await timed(() => D.detectPeople(models['movenet-multipose'], im.img, cfg.opts));
      byImage.set(im.id, people);
      times.push(ms);
    }
    const s = poseScores(coco, byImage);
    report.pose[cfg.label] = { ...s, ms: times.map(Math.round) };
    out(`pose [${cfg.label}]: ${s.rows.length} people, mean OKS ${s.oks.toFixed(3)}, PCK@0.2 ${s.pck.toFixed(3)} (visible only ${s.pck_visible.toFixed(3)}); ms per image ${times.map(Math.round).join(' ')}`);
    if (cfg === poseConfigs[0]) {
      for (const r of s.rows) out(`  image ${r.image} ann ${r.ann} (${r.num_keypoints} kp, area ${Math.round(r.area)}): OKS ${r.oks.toFixed(3)}, PCK ${r.pck.toFixed(3)}`);
    }
  }

  // ---- Objects
  const photos = ['1', '2', '3'].map((id) => ({
    id, img: readImage(path.join(t3dDir, id, 'img.jpg')),
    gt: JSON.parse(fs.readFileSync(path.join(t3dDir, id, 'detections.json'), 'utf8')),
  }));
  const objConfigs = [
    { model: 'centernet', label: 'centernet', opts: {} },
    { model: 'nanodet', label: 'nanodet', opts: {} },
  ];
  if (variants) {
    objConfigs.push({ model: 'centernet', label: 'centernet BGR', opts: { bgr: true } });
    objConfigs.push({ model: 'nanodet', label: 'nanodet RGB/255 (human library)', opts: { norm: 'rgb-255' } });
    objConfigs.push({ model: 'nanodet', label: 'nanodet centre offset 0', opts: { centreOffset: 0 } });
    objConfigs.push({ model: 'centernet', label: 'centernet stretched to square', opts: { stretch: true } });
    objConfigs.push({ model: 'nanodet', label: 'nanodet stretched to square', opts: { stretch: true } });
    for (const minScore of [0.2, 0.25, 0.35, 0.4]) {
      objConfigs.push({ model: 'centernet', label: `centernet score>=${minScore}`, opts: { minScore } });
      objConfigs.push({ model: 'nanodet', label: `nanodet score>=${minScore}`, opts: { minScore } });
    }
  }
  // The COCO photos' annotated people as a second, larger check of the object models.
  const cocoPersons = cocoImages.map((im) => ({
    id: im.id, img: im.img,
    gt: coco.annotations.filter((a) => a.image_id === im.id && !a.iscrowd)
      .map((a) => ({ bbox: [a.bbox[0], a.bbox[1], a.bbox[0] + a.bbox[2], a.bbox[1] + a.bbox[3]], class: 'person' })),
  }));
  for (const cfg of objConfigs) {
    let pf = 0;
    let pt = 0;
    for (const p of cocoPersons) {
      const r = recall(p.gt, await D.detectObjects(models[cfg.model], p.img, cfg.opts), true);
      pf += r.found;
      pt += r.total;
    }
    const per = [];
    let fa = 0;
    let fc = 0;
    let total = 0;
    let ndet = 0;
    const times = [];
    for (const p of photos) {
      const [dets, ms] = await timed(() => D.detectObjects(models[cfg.model], p.img, cfg.opts));
      times.push(ms);
      const a = recall(p.gt, dets, false);
      const c = recall(p.gt, dets, true);
      per.push({ photo: p.id, agnostic: a.found, mapped: c.found, gt: a.total, detections: dets.length });
      fa += a.found;
      fc += c.found;
      total += a.total;
      ndet += dets.length;
    }
    report.objects[cfg.label] = { per, agnostic: fa / total, mapped: fc / total, detections: ndet, ms: times.map(Math.round), cocoPersons: { found: pf, total: pt } };
    out(`objects [${cfg.label}]: Total3D recall@0.5 agnostic ${fa}/${total} = ${(fa / total).toFixed(3)}, mapped ${fc}/${total} = ${(fc / total).toFixed(3)}, ${ndet} detections; COCO persons ${pf}/${pt}; `
      + `per photo ${per.map((r) => `${r.photo}: ${r.agnostic}/${r.mapped}/${r.gt} (${r.detections} det)`).join(', ')}; ms ${times.map(Math.round).join(' ')}`);
  }

  // ---- The whole CLI, one process per image (node start, model load, decode, both models)
  const cli = path.join(here, 'detect.mjs');
  const files = [...cocoImages.map((im) => path.join(cocoDir, im.file_name)), ...photos.map((p) => path.join(t3dDir, p.id, 'img.jpg'))];
  const walls = [];
  let stable = true;
  for (const f of files) {
    const t = performance.now();
    const a = execFileSync(process.execPath, [cli, f], { encoding: 'utf8' });
    walls.push(performance.now() - t);
    const b = execFileSync(process.execPath, [cli, f], { encoding: 'utf8' });
    const strip = (s) => { const j = JSON.parse(s); delete j.ms; return JSON.stringify(j); };
    if (strip(a) !== strip(b)) stable = false;
    report.cli[path.basename(path.dirname(f)) + '/' + path.basename(f)] = JSON.parse(a).ms;
  }
  report.cli.wallMs = walls.map(Math.round);
  report.cli.deterministic = stable;
  out(`CLI wall time per image (node start + load + both models) ms: ${walls.map(Math.round).join(' ')}; same output twice: ${stable}`);
  out(`CLI ms fields: ${JSON.stringify(Object.fromEntries(Object.entries(report.cli).filter(([k]) => k.includes('/'))))}`);
  if (jsonOut) fs.writeFileSync(jsonOut, `${JSON.stringify(report, null, 1)}\n`);
  return 0;
}

console.log = console.error; // tfjs notices to stderr; the report goes to stdout
console.warn = console.error;
main().then((c) => { process.exitCode = c; }, (e) => {
  process.stderr.write(`measure: ${e.stack || e}\n`);
  process.exitCode = 1;
});
