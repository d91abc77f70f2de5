// The explorer's worker: one instance of the collision engine (pendular-engine.js, which
// precedes this file in the worker's source, engine-source.js) answering the page's requests off
// the main thread, so that the page never waits on a sweep.
/* global createPendularEngine */
'use strict';

const engineReady = createPendularEngine();

self.onmessage = async (event) => {
  const { id, kind, request } = event.data;
  const engine = await engineReady;
  const started = performance.now();
  let reply;
  try {
    if (kind === 'sweep') reply = JSON.parse(engine.sweep(JSON.stringify(request)));
    else if (kind === 'collide') reply = JSON.parse(engine.collide(JSON.stringify(request)));
    else if (kind === 'describe') reply = JSON.parse(engine.describeCase(request.toml, request.name));
    else if (kind === 'options') reply = { options: JSON.parse(engine.options()), version: engine.version() };
    else reply = { error: `unknown request '${kind}'` };
  } catch (e) {
    reply = { error: `the engine failed: ${e && e.message ? e.message : e}` };
  }
  self.postMessage({ id, reply, ms: performance.now() - started });
};
