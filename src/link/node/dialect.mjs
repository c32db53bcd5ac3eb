// mavoid's MAVLink dialect for node-mavlink, generated from src/link/dialect/mavoid.xml by
// mavlink-mappings-gen (TypeScript out, transpiled by TypeScript 5), so that tests decode the
// dialect from its XML and not from the C++ definitions they check.
import { createRequire } from 'node:module';
import { spawnSync } from 'node:child_process';
import { mkdtempSync, writeFileSync, rmSync } from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const require = createRequire(path.join(here, 'package.json'));

export function loadDialect(xml) {
  const gen = spawnSync(process.execPath, [require.resolve('mavlink-mappings-gen/dist/cli.js'), xml], { encoding: 'utf8' });
  if (gen.status !== 0) throw new Error(`mavlink-mappings-gen failed on ${xml}: ${gen.stderr}`);
  const tsSource = gen.stdout.slice(gen.stdout.indexOf('\n/**'));  // after its "Generating..." line
  const ts = require('typescript');
  const lib = path.dirname(require.resolve('mavlink-mappings/dist/lib/mavlink.js'));
  const header = [
    `import { int8_t, uint8_t, int16_t, uint16_t, int32_t, uint32_t, int64_t, uint64_t, float, double } from '${lib}/types'`,
    `import { MavLinkPacketRegistry, MavLinkPacketField, MavLinkData, MavLinkCommandRegistry } from '${lib}/mavlink'`,
  ].join('\n');
  const js = ts.transpileModule(header + '\n' + tsSource.replaceAll("from './common'", `from '${lib}/common'`),
    { compilerOptions: { module: ts.ModuleKind.CommonJS, target: ts.ScriptTarget.ES2020 } }).outputText;
  const dir = mkdtempSync(path.join(os.tmpdir(), 'mavoid-dialect-'));
  try {
    writeFileSync(path.join(dir, 'mavoid.cjs'), js);
    return require(path.join(dir, 'mavoid.cjs'));
  } finally {
    rmSync(dir, { recursive: true, force: true });
  }
}
