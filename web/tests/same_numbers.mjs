// The WebAssembly engine against the native program: each shipped Stokes' cradle case × the four
// models and a composition × 12 Stokes numbers, swept by the engine the page runs, and each point
// run again by `pendular collide CASE --set model.name=... --set sphere1.speed=U --json`, the
// speed the wasm sweep chose (printed in the shortest form that reads back to the same double).
// Every e must agree to 1e-12 relative, and every outcome and step count exactly.
//
// node same_numbers.mjs --engine pendular-engine.js --cli PENDULAR --examples DIR
import { execFileSync } from 'node:child_process';
import { readFileSync } from 'node:fs';
import { createRequire } from 'node:module';
import { join, resolve } from 'node:path';

const args = Object.fromEntries(process.argv.slice(2).reduce((acc, a, k, all) => {
  if (a.startsWith('--')) acc.push([a.slice(2), all[k + 1]]);
  return acc;
}, []));
const require = createRequire(import.meta.url);
const engine = await require(resolve(args.engine))();

const CASES = ['stokes-cradle-ss-3000cp', 'stokes-cradle-ss-10000cp', 'stokes-cradle-cs-3000cp', 'stokes-cradle-cs-10000cp'];
const COMPOSITION = 'davis+glass-transition+washino+rabinovich+none';
const MODELS = ['easo', 'washino', 'davis-og', 'davis-pgt', COMPOSITION];
const TOLERANCE = 1e-12;

/// The CLI's overrides for a model name: a preset's, or a composition's five slots.
function modelSettings(model) {
  if (!model.includes('+')) return ['--set', `model.name=${model}`];
  const slots = ['lubrication', 'rebound', 'bridge_volume', 'capillary', 'tangential'];
  return ['--set', 'model.name=dry', ...model.split('+').flatMap((part, k) => ['--set', `model.${slots[k]}=${part}`])];
}

let points = 0;
let failures = 0;
let worst = 0;
for (const name of CASES) {
  const file = join(resolve(args.examples), `${name}.toml`);
  const reply = JSON.parse(engine.sweep(JSON.stringify({ toml: readFileSync(file, 'utf8'), name, models: MODELS, stokes: { min: 0.2, max: 12, count: 12 } })));
  if (reply.error) {
    console.log(`FAIL ${name}: the wasm engine refused it: ${reply.error}`);
    ++failures;
    continue;
  }
  for (const p of reply.points) {
    ++points;
    const out = execFileSync(args.cli, ['collide', file, ...modelSettings(p.model), '--set', `sphere1.speed=${p.speed}`, '--json'], { encoding: 'utf8' });
    const native = JSON.parse(out);
    const relative = Math.abs(native.restitution - p.restitution) / Math.max(Math.abs(native.restitution), 1e-300);
    const difference = native.restitution === p.restitution ? 0 : relative;
    worst = Math.max(worst, difference);
    const same = difference <= TOLERANCE && native.outcome === p.outcome && native.steps === p.steps;
    if (!same) {
      ++failures;
      console.log(`FAIL ${name} ${p.model} St ${p.target_stokes}: wasm e ${p.restitution} ${p.outcome} ${p.steps} steps, ` +
        `native e ${native.restitution} ${native.outcome} ${native.steps} steps`);
    }
  }
}
const exact = worst === 0 ? ' (bit for bit)' : '';
console.log(`wasm against native: ${points} collisions, largest relative difference in e ${worst.toExponential(2)}${exact}`);
console.log(`${points - failures} passed, ${failures} failed`);
process.exit(failures || points !== CASES.length * MODELS.length * 12 ? 1 : 0);
