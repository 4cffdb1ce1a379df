// Loads the pinned web-ifc (npm, installed by scripts/install-deps.sh into
// tools/node) with a clear message when it is missing. WEB_IFC_DIR overrides.
import fs from 'fs';
import path from 'path';
import { fileURLToPath, pathToFileURL } from 'url';

const here = path.dirname(fileURLToPath(import.meta.url));
const dir = process.env.WEB_IFC_DIR || path.join(here, '..', '..', 'tools', 'node', 'node_modules', 'web-ifc');
const entry = path.join(dir, 'web-ifc-api-node.js');
if (!fs.existsSync(entry)) {
  console.error(`ifc_to_scene: web-ifc not found at ${dir}; run scripts/install-deps.sh ` +
                '(npm install --prefix tools/node web-ifc@0.0.78)');
  process.exit(3);
}
// web-ifc's messages (e.g. "No basis found for brep") go through console.log /
// console.error, bound when the module loads: wrapped first, they are kept as
// warnings and printed on stderr.
export const webIfcMessages = [];
for (const name of ['log', 'error']) {
  const print = console[name].bind(console);
  console[name] = (...args) => {
    const msg = args.join(' ');
    if (!msg.includes('WEB-IFC')) return print(...args);
    webIfcMessages.push(msg.trim());
    process.stderr.write(msg + '\n');
  };
}
const W = await import(pathToFileURL(entry).href);
export const WEB_IFC_VERSION = JSON.parse(fs.readFileSync(path.join(dir, 'package.json'), 'utf8')).version;
export default W;
