// The Khronos glTF validator on every .glb and .gltf file given or found under the folders given:
//   node validate.js PATH...
// Prints each file's counts and any messages; exits 1 unless every file has 0 errors and 0 warnings.
'use strict';
const fs = require('fs');
const path = require('path');
const validator = require('gltf-validator');

function gltfFiles(p) {
  if (fs.statSync(p).isDirectory()) {
    return fs.readdirSync(p).sort().flatMap((name) => gltfFiles(path.join(p, name)));
  }
  return /\.(glb|gltf)$/.test(p) ? [p] : [];
}

async function main() {
  const files = process.argv.slice(2).flatMap(gltfFiles);
  if (files.length === 0) {
    console.error('validate.js: no .glb or .gltf files found');
    process.exit(1);
  }
  let bad = 0;
  for (const file of files) {
    const report = await validator.validateBytes(new Uint8Array(fs.readFileSync(file)), {
      uri: path.basename(file),
      maxIssues: 100,
    });
    const { numErrors, numWarnings, numInfos, numHints } = report.issues;
    console.log(`${file}: ${numErrors} errors, ${numWarnings} warnings, ${numInfos} infos, ${numHints} hints`);
    for (const m of report.issues.messages) {
      console.log(`  [${['error', 'warning', 'info', 'hint'][m.severity]}] ${m.code} ${m.pointer || ''}: ${m.message}`);
    }
    if (numErrors > 0 || numWarnings > 0) bad += 1;
  }
  console.log(`gltf-validator ${validator.version()}: ${files.length - bad} passed, ${bad} failed`);
  process.exit(bad > 0 ? 1 : 0);
}

main().catch((e) => {
  console.error(`validate.js: ${e}`);
  process.exit(1);
});
