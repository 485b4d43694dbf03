#!/usr/bin/env node
// node photo/detect.mjs IMAGE [--no-objects] [--no-people] [--objects-model NAME]
// Prints one JSON object on stdout: the image's size, its objects (COCO classes) and its
// people (COCO-17 keypoints), in pixels of the upright image (x right, y down, origin at
// the top-left corner of the top-left pixel). Everything but "ms" is the same for the
// same image. Exit codes: 0 done, 2 bad usage or an image that cannot be read or decoded,
// 1 internal failure (a model that does not load or run).

// tfjs prints notices with console.log/warn; stdout carries the JSON alone.
console.log = console.error;
console.warn = console.error;
console.info = console.error;

const USAGE = `usage: node photo/detect.mjs IMAGE [--no-objects] [--no-people] [--objects-model centernet|nanodet]
                 [--objects-min-score S] [--people-min-score S]
  IMAGE               a JPEG (EXIF orientation applied) or PNG file
  --no-objects        skip the object detector ("objects": [], "models.objects": null)
  --no-people         skip the pose model ("people": [], "models.people": null)
  --objects-model     the object detector: nanodet (default) or centernet
  --objects-min-score keep objects scoring at least S (default 0.3)
  --people-min-score  keep people scoring at least S (default 0.2)
Prints {"width","height","orientation","objects":[{bbox,class,score}],
"people":[{bbox,score,keypoints:[[x,y,score] x 17]}],"models","ms"} as one JSON line.
Exit: 0 done, 2 bad usage or unreadable image, 1 internal failure.`;

const OBJECT_MODELS = ['nanodet', 'centernet']; // the first is the default

function parseArgs(argv) {
  const a = { image: null, objects: true, people: true, objectsModel: OBJECT_MODELS[0], objectsMinScore: undefined, peopleMinScore: undefined };
  const score = (opt, v) => {
    const x = Number(v);
    if (v === undefined || v === '' || !Number.isFinite(x) || x < 0 || x > 1) throw new Error(`${opt}: a score in [0, 1], not ${v}`);
    return x;
  };
  for (let i = 0; i < argv.length; i++) {
    const s = argv[i];
    if (s === '--no-objects') a.objects = false;
    else if (s === '--no-people') a.people = false;
    else if (s === '--objects-model') a.objectsModel = argv[++i];
    else if (s === '--objects-min-score') a.objectsMinScore = score(s, argv[++i]);
    else if (s === '--people-min-score') a.peopleMinScore = score(s, argv[++i]);
    else if (s === '-h' || s === '--help') a.help = true;
    else if (s.startsWith('-')) throw new Error(`unknown option ${s}`);
    else if (a.image === null) a.image = s;
    else throw new Error(`one image only (got ${a.image} and ${s})`);
  }
  if (!OBJECT_MODELS.includes(a.objectsModel)) throw new Error(`--objects-model: ${OBJECT_MODELS.join(' or ')}, not ${a.objectsModel}`);
  if (!a.help && a.image === null) throw new Error('no image given');
  return a;
}

async function main() {
  let args;
  try {
    args = parseArgs(process.argv.slice(2));
  } catch (e) {
    process.stderr.write(`detect: ${e.message}\n${USAGE}\n`);
    return 2;
  }
  if (args.help) {
    process.stdout.write(`${USAGE}\n`);
    return 0;
  }
  const { readImage, ImageError } = await import('./image.mjs');
  const t0 = performance.now();
  let img;
  try {
    img = readImage(args.image);
  } catch (e) {
    if (e instanceof ImageError) {
      process.stderr.write(`detect: ${e.message}\n`);
      return 2;
    }
    throw e;
  }
  const t1 = performance.now();
  const D = await import('./detector.mjs');
  const objModel = args.objects ? await D.loadModel(args.objectsModel) : null;
  const peopleModel = args.people ? await D.loadModel(D.PEOPLE_MODEL) : null;
  const t2 = performance.now();
  const objects = objModel ? await D.detectObjects(objModel, img, { minScore: args.objectsMinScore }) : [];
  const t3 = performance.now();
  const people = peopleModel ? await D.detectPeople(peopleModel, img, { minScore: args.peopleMinScore }) : [];
  const t4 = performance.now();
  const ms = (v) => Math.round(v * 10) / 10;
  const result = {
    width: img.width,
    height: img.height,
    orientation: img.orientation,
    objects,
    people,
    models: { objects: objModel ? objModel.label : null, people: peopleModel ? peopleModel.label : null },
    ms: { decode: ms(t1 - t0), load: ms(t2 - t1), objects: ms(t3 - t2), people: ms(t4 - t3) },
  };
  process.stdout.write(`${JSON.stringify(result)}\n`);
  return 0;
}

main().then((code) => { process.exitCode = code; }, (e) => {
  process.stderr.write(`detect: internal failure: ${e && e.stack ? e.stack : e}\n`);
  process.exitCode = 1;
});
