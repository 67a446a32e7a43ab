// Runs the Khronos glTF validator (npm package gltf-validator, installed by scripts/setup.sh
// into tools/gltf/node_modules) on one .glb/.gltf file and prints its report as JSON.
// Usage: node tools/gltf_validate.js FILE   (exit 0: no errors, 1: errors, 2: could not run)
const fs = require('fs');
const path = require('path');
let validator;
try {
  validator = require(path.join(__dirname, 'gltf', 'node_modules', 'gltf-validator'));
} catch (e) {
  console.error('gltf_validate: gltf-validator is not installed under tools/gltf (run scripts/setup.sh)');
  process.exit(2);
}
const file = process.argv[2];
if (!file) {
  console.error('usage: node tools/gltf_validate.js FILE');
  process.exit(2);
}
const bytes = new Uint8Array(fs.readFileSync(file));
validator.validateBytes(bytes, { uri: path.basename(file), maxIssues: 100 })
  .then((report) => {
    console.log(JSON.stringify(report, null, 1));
    process.exit(report.issues.numErrors === 0 ? 0 : 1);
  })
  .catch((error) => {
    console.error('gltf_validate: ' + error);
    process.exit(2);
  });
