// The figures measure.mjs reports: COCO's OKS and PCK for keypoints, recall at IoU 0.5
// with the COCO -> NYU class map for boxes.
import { iou } from './detector.mjs';

export const SIGMAS = [0.26, 0.25, 0.25, 0.35, 0.35, 0.79, 0.79, 0.72, 0.72, 0.62, 0.62, 1.07, 1.07, 0.87, 0.87, 0.89, 0.89].map((s) => s / 10);
export const PCK_FRACTION = 0.2;

// COCO's OKS of one detection against one annotation (pycocotools' computeOks, labelled
// keypoints only).
export function oks(ann, kps) {
  let sum = 0;
  let n = 0;
  for (let k = 0; k < 17; k++) {
    const v = ann.keypoints[3 * k + 2];
    if (v <= 0) continue;
    const dx = kps[k][0] - ann.keypoints[3 * k];
    const dy = kps[k][1] - ann.keypoints[3 * k + 1];
    const vars = (2 * SIGMAS[k]) ** 2;
    sum += Math.exp(-(dx * dx + dy * dy) / vars / (ann.area + Number.EPSILON) / 2);
    n++;
  }
  return n ? sum / n : 0;
}

// Fraction of the labelled keypoints (v > 0; minV 2 for the visible ones) within
// PCK_FRACTION of the annotation's bbox diagonal.
export function pck(ann, kps, minV = 1) {
  const diag = Math.hypot(ann.bbox[2], ann.bbox[3]);
  let ok = 0;
  let n = 0;
  for (let k = 0; k < 17; k++) {
    if (ann.keypoints[3 * k + 2] < minV) continue;
    n++;
    const d = Math.hypot(kps[k][0] - ann.keypoints[3 * k], kps[k][1] - ann.keypoints[3 * k + 1]);
    if (d <= PCK_FRACTION * diag) ok++;
  }
  return n ? ok / n : 0;
}

// COCO class -> the NYU-40 / SUN RGB-D names it stands for (detections.json spells
// refrigerator "refridgerator"; it is normalised before matching).
export const COCO_TO_NYU = {
  chair: ['chair'], couch: ['sofa'], bed: ['bed'], 'dining table': ['table', 'desk'],
  tv: ['tv', 'television', 'monitor'], refrigerator: ['refrigerator'], toilet: ['toilet'], sink: ['sink'],
  'potted plant': ['plant'], book: ['book', 'books'], laptop: ['laptop'], person: ['person'],
  backpack: ['bag'], handbag: ['bag'], suitcase: ['bag'], bench: ['bench'], microwave: ['microwave'],
  oven: ['oven'], clock: ['clock'], vase: ['vase'],
};
export const nyuName = (c) => (c === 'refridgerator' ? 'refrigerator' : c);

// Greedy one-to-one matching at IoU >= 0.5, pairs by decreasing IoU.
export function recall(gt, dets, classAware) {
  const pairs = [];
  gt.forEach((g, i) => dets.forEach((d, j) => {
    if (classAware && !(COCO_TO_NYU[d.class] || []).includes(nyuName(g.class))) return;
    const v = iou(g.bbox, d.bbox);
    if (v >= 0.5) pairs.push([v, i, j]);
  }));
  pairs.sort((a, b) => b[0] - a[0] || a[1] - b[1] || a[2] - b[2]);
  const gUsed = new Set();
  const dUsed = new Set();
  for (const [, i, j] of pairs) {
    if (gUsed.has(i) || dUsed.has(j)) continue;
    gUsed.add(i);
    dUsed.add(j);
  }
  return { found: gUsed.size, total: gt.length };
}
