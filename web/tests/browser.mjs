// Drives the explorer in headless Chromium (Debian `chromium`, through npm `puppeteer-core`):
// the page opens from file:// with every network request refused, draws the four curves, a
// slider moved from the keyboard changes davis-pgt's curve and no other, a clicked point shows
// its trajectories, a dropped measurements.csv is drawn, the exported TOML run by the program
// gives the page's numbers, and the link restores the view. Saves screenshots (desktop, phone)
// and prints the sweep latency (the median of 10 recomputations, 4 models × 40 points).
//
// node browser.mjs --site SITE --cli PENDULAR --out DIR [--chromium PATH] [--latency-only]
import { execFileSync } from 'node:child_process';
import { mkdirSync, readFileSync, writeFileSync } from 'node:fs';
import { join, resolve } from 'node:path';
import { pathToFileURL } from 'node:url';
import puppeteer from 'puppeteer-core';

const args = Object.fromEntries(process.argv.slice(2).reduce((acc, a, k, all) => {
  if (a.startsWith('--')) acc.push([a.slice(2), all[k + 1] && !all[k + 1].startsWith('--') ? all[k + 1] : true]);
  return acc;
}, []));
const site = resolve(args.site);
const out = resolve(args.out);
const cli = args.cli && resolve(args.cli);
mkdirSync(out, { recursive: true });

let failures = 0;
let checks = 0;
function check(ok, what, detail = '') {
  ++checks;
  if (!ok) ++failures;
  console.log(`${ok ? 'ok  ' : 'FAIL'} ${what}${detail ? `: ${detail}` : ''}`);
}

const browser = await puppeteer.launch({
  executablePath: args.chromium || '/usr/bin/chromium',
  headless: true,
  // As root (CI) Chromium needs --no-sandbox; nothing else is relaxed (no file-access flags).
  args: ['--no-sandbox', '--disable-gpu'],
});

/// A page on which any request that would leave the machine is refused and recorded.
async function offlinePage(viewport) {
  const page = await browser.newPage();
  await page.setViewport(viewport);
  const refused = [];
  await page.setRequestInterception(true);
  page.on('request', (r) => {
    const url = r.url();
    if (/^(file|data|blob):/.test(url)) r.continue();
    else {
      refused.push(url);
      r.abort();
    }
  });
  const errors = [];
  page.on('pageerror', (e) => errors.push(e.message));
  return { page, refused, errors };
}

async function generation(page) {
  return page.evaluate(() => Number(document.body.dataset.generation || 0));
}

/// Waits for a sweep newer than `after` to be drawn (or to fail) and returns its record.
async function nextSweep(page, after) {
  await page.waitForFunction((g) => Number(document.body.dataset.generation || 0) > g &&
    ['done', 'error'].includes(document.body.dataset.sweep), { timeout: 60000 }, after);
  return page.evaluate(() => self.pendularLastSweep);
}

function curveOf(sweep, model) {
  return sweep.points.filter((p) => p.model === model).map((p) => p.restitution);
}

const indexUrl = pathToFileURL(join(site, 'index.html')).href;
const { page, refused, errors } = await offlinePage({ width: 1280, height: 900 });
await page.goto(indexUrl);
let sweep = await nextSweep(page, 0);
check(!sweep.error && sweep.collisions === 160, 'the page opens from file:// and sweeps 4 models × 40 points',
  sweep.error || `${sweep.collisions} collisions in ${sweep.ms.toFixed(0)} ms`);

// Latency: P_GT moved one step at a time from the keyboard, each change recomputed.
const latencies = [];
await page.focus('#glass_transition_pressure-slider');
for (let k = 0; k < 10; ++k) {
  const g = await generation(page);
  await page.keyboard.press('ArrowRight');
  const s = await nextSweep(page, g);
  if (!s.error) latencies.push(s.ms);
}
latencies.sort((a, b) => a - b);
const median = latencies[Math.floor(latencies.length / 2)];
console.log(`sweep latency in Chromium: median ${median.toFixed(1)} ms, range ${latencies[0].toFixed(1)}–${latencies.at(-1).toFixed(1)} ms ` +
  `over ${latencies.length} recomputations of 4 models × 40 points on ${sweep.workers} workers`);
writeFileSync(join(out, 'latency.json'), JSON.stringify({ median_ms: median, all_ms: latencies, workers: sweep.workers, collisions: 160 }, null, 1));
if (args['latency-only']) {
  await browser.close();
  process.exit(latencies.length === 10 ? 0 : 1);
}

// A slider moves the curve it should: P_GT acts on davis-pgt alone.
const before = await page.evaluate(() => self.pendularLastSweep);
const g0 = await generation(page);
for (let k = 0; k < 40; ++k) await page.keyboard.press('ArrowRight');
sweep = await nextSweep(page, g0);  // the last: the page draws no sweep a newer change superseded
const pgtBefore = curveOf(before, 'davis-pgt');
const pgtAfter = curveOf(sweep, 'davis-pgt');
check(pgtBefore.some((e, k) => e !== pgtAfter[k]), 'moving the P_GT slider changes the davis-pgt curve');
check(['easo', 'washino', 'davis-og'].every((m) => JSON.stringify(curveOf(before, m)) === JSON.stringify(curveOf(sweep, m))),
  'and leaves the other three curves as they were');

// A clicked point shows that collision.
await page.$eval('#curves', (e) => e.scrollIntoView());
const at = await page.evaluate(() => self.pendularCurves.pointPosition(3, 30));
await page.mouse.move(at.x - 20, at.y);
await page.mouse.move(at.x, at.y, { steps: 4 });  // uPlot follows the cursor on mouse moves
await new Promise((r) => setTimeout(r, 250));
await page.mouse.click(at.x, at.y);
await page.waitForFunction(() => document.body.dataset.trajectory, { timeout: 30000 }).catch(() => {});
const summary = await page.$eval('#trajectory-summary', (e) => e.textContent) ||
  `no summary; clicked ${JSON.stringify(at)} on ${await page.evaluate((x, y) => document.elementFromPoint(x, y)?.className, at.x, at.y)}`;
check(/^davis-pgt at St = /.test(summary) && /e = 0\.\d{4}/.test(summary), 'clicking a point of davis-pgt draws its trajectories', summary);

// A composition of parts is a fifth curve.
let g = await generation(page);
await page.click('#composed-on');
sweep = await nextSweep(page, g);
check(!sweep.error && sweep.collisions === 200 && sweep.points.at(-1).model === 'davis+glass-transition+washino+rabinovich+none',
  'ticking "a composition of parts" adds its curve', sweep.error || `${sweep.collisions} collisions`);

// The exported TOML, run by the program, gives the page's numbers.
await page.click('#export');
const toml = await page.$eval('#toml', (e) => e.textContent);
const command = await page.$eval('#command', (e) => e.textContent);
const file = join(out, 'exported.toml');
writeFileSync(file, toml);
if (cli) {
  const [, , ...rest] = command.split(' ');
  const cliArgs = ['sweep', file, ...rest.slice(1), '--no-plot', '--fresh', '--threads', '2', '--out', join(out, 'cli-sweep')];
  execFileSync(cli, cliArgs, { stdio: ['ignore', 'ignore', 'inherit'] });
  const rows = readFileSync(join(out, 'cli-sweep', 'sweep.csv'), 'utf8').split('\n').filter((l) => l && !l.startsWith('#'));
  const header = rows.shift().split(',');
  const iModel = header.indexOf('model');
  const iE = header.indexOf('restitution');
  const iOutcome = header.indexOf('outcome');
  let worst = 0;
  let sameOutcomes = rows.length === sweep.points.length;
  rows.forEach((row, k) => {
    const f = row.split(',');
    const p = sweep.points[k];
    if (!p || f[iModel] !== p.model || f[iOutcome] !== p.outcome) sameOutcomes = false;
    else worst = Math.max(worst, Math.abs(Number(f[iE]) - p.restitution));
  });
  // sweep.csv prints e to 10 significant digits.
  check(sameOutcomes && worst <= 5e-10, `the exported case, run as "${command}", gives the page's ${rows.length} points`,
    `largest |Δe| ${worst.toExponential(2)} (the table's 10 digits)`);
} else {
  check(false, 'no --cli given: the exported TOML was not run');
}

// A dropped measurements.csv is drawn over the curves.
const csv = cli
  ? (execFileSync(cli, ['analyze', resolve(site, '../../../examples/tracks'), '--table', join(out, 'measurements.csv'), '--no-plot'], { stdio: ['ignore', 'ignore', 'inherit'] }),
    readFileSync(join(out, 'measurements.csv'), 'utf8'))
  : 'stokes,restitution,restitution_error\n2,0.3,0.05\n';
const expectedRows = csv.split('\n').filter((l) => l.trim() && !l.startsWith('#')).length - 1;
const seriesBefore = await page.evaluate(() => self.pendularCurves.seriesCount());
await page.evaluate((text) => {
  const data = new DataTransfer();
  data.items.add(new File([text], 'measurements.csv', { type: 'text/csv' }));
  document.dispatchEvent(new DragEvent('drop', { dataTransfer: data, bubbles: true, cancelable: true }));
}, csv);
await page.waitForFunction(() => document.body.dataset.measured, { timeout: 10000 });
const measured = await page.evaluate(() => [Number(document.body.dataset.measured), self.pendularCurves.seriesCount(), document.getElementById('measured-status').textContent]);
check(measured[0] === expectedRows && measured[1] === seriesBefore + 1, 'a dropped measurements.csv is drawn as one more series', measured[2]);
await page.evaluate(() => window.scrollTo(0, 0));
await page.screenshot({ path: join(out, 'explorer-desktop.png'), fullPage: false });

// The link restores the view: the same case file from a fresh page.
const link = page.url();
const second = await offlinePage({ width: 390, height: 844, deviceScaleFactor: 2, isMobile: true, hasTouch: true });
await second.page.goto(link);
const phoneSweep = await nextSweep(second.page, 0);
await second.page.$eval('#export', (e) => e.click());
const toml2 = await second.page.$eval('#toml', (e) => e.textContent);
check(toml2 === toml && !phoneSweep.error && phoneSweep.collisions === 200, 'the link reproduces the view (case, parameters, models, axis)',
  toml2 === toml ? link : `${link}\n${toml2}\n--- differs from ---\n${toml}`);
await second.page.screenshot({ path: join(out, 'explorer-phone.png'), fullPage: false });
await second.page.$eval('#curves', (e) => e.scrollIntoView());
await second.page.screenshot({ path: join(out, 'explorer-phone-figure.png'), fullPage: false });

// Bad input is a message naming the key and its valid range, not a broken page. The desktop
// page comes to the front again: a background tab's animation frames and timers are throttled.
await page.bringToFront();
g = await generation(page);
await page.$eval('#viscosity-value', (e) => { e.value = '-1'; e.dispatchEvent(new Event('change')); });
sweep = await nextSweep(page, g);
const message = await page.$eval('#error', (e) => (e.hidden ? '' : e.textContent));
check(Boolean(sweep.error) && /liquid\.viscosity/.test(message) && /\(0, 1000000\]/.test(message), 'a negative viscosity is refused with the key and its range', message);

check(refused.length === 0 && second.refused.length === 0, 'nothing was fetched from the network', [...refused, ...second.refused].join(' '));
check(errors.length === 0 && second.errors.length === 0, 'no script error', [...errors, ...second.errors].join(' | '));

await browser.close();
console.log(`${checks - failures} passed, ${failures} failed`);
process.exit(failures ? 1 : 0);
