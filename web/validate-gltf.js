#!/usr/bin/env node
// Runs the Khronos glTF validator on one .glb/.gltf file. Prints a one-line summary
// ("errors N warnings N infos N hints N"), then every message; exits 1 when there are errors,
// 2 when the file cannot be read. Used by tests/render_test.cc.
'use strict';
const fs = require('fs');
const path = require('path');
const validator = require('gltf-validator');

const file = process.argv[2];
if (!file) {
  console.error('usage: validate-gltf.js FILE.glb');
  process.exit(2);
}
let bytes;
try {
  bytes = new Uint8Array(fs.readFileSync(file));
} catch (e) {
  console.error(`${file}: ${e.message}`);
  process.exit(2);
}
validator
  .validateBytes(bytes, { uri: path.basename(file), maxIssues: 200 })
  .then((report) => {
    const i = report.issues;
    console.log(`errors ${i.numErrors} warnings ${i.numWarnings} infos ${i.numInfos} hints ${i.numHints}`);
    const severity = ['error', 'warning', 'info', 'hint'];
    for (const m of i.messages) console.log(`${severity[m.severity]} ${m.code} ${m.pointer || ''}: ${m.message}`);
    process.exit(i.numErrors > 0 ? 1 : 0);
  })
  .catch((e) => {
    console.error(`${file}: validator failed: ${e}`);
    process.exit(2);
  });
