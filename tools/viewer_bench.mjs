// viewer_bench.mjs URL: opens the viewer at URL in Debian's headless Chromium (puppeteer-core from
// viewer/node_modules), and prints as JSON the time from navigation to the first frame drawn, and the frames
// drawn per second while playing for kPlaySeconds (the page's own timer, window.mocapViewer.drawsPerSecond),
// with the animation frames that waited for data. A measurement, not a test: tools/viewer_bench.sh runs it.
import path from 'node:path';
import fs from 'node:fs';
import os from 'node:os';
import {launchChromium} from './headless_chromium.mjs';
const kPlaySeconds = 10;

const [url] = process.argv.slice(2);
const profile = fs.mkdtempSync(path.join(os.tmpdir(), 'viewer-bench-'));
const browser = await launchChromium({userDataDir: profile, viewport: {width: 1280, height: 720}});
try {
  const page = await browser.newPage();
  // The first load is cold (a browser just started: no compiled bundle, no shader cache, the GPU process
  // starting); the second warm, what a person sees when opening the viewer in a running browser.
  const coldStart = Date.now();
  await page.goto(url, {waitUntil: 'load'});
  await page.waitForFunction(() => window.mocapViewer && window.mocapViewer.ready, {timeout: 60000});
  const coldFirstFrameS = (Date.now() - coldStart) / 1000;
  const cold = await page.evaluate(() => ({index: window.mocapViewer.indexLoadedMs, first: window.mocapViewer.firstFrameMs,
                                           timings: window.mocapViewer.startTimings || null}));
  const start = Date.now();
  await page.goto(url, {waitUntil: 'load'});
  await page.waitForFunction(() => window.mocapViewer && window.mocapViewer.ready, {timeout: 60000});
  const firstFrameS = (Date.now() - start) / 1000;
  const numFrames = await page.evaluate(() => window.mocapViewer.numFrames);
  await page.evaluate(() => window.mocapViewer.play(true));
  const samples = [];
  for (let s = 0; s < kPlaySeconds; ++s) {
    await new Promise((resolve) => setTimeout(resolve, 1000));
    samples.push(await page.evaluate(() => window.mocapViewer.drawsPerSecond));
  }
  const state = await page.evaluate(() => ({indexMs: window.mocapViewer.indexLoadedMs, firstMs: window.mocapViewer.firstFrameMs, frameA: window.mocapViewer.frameA, waiting: window.mocapViewer.waitingForData,
                                            errors: window.mocapViewer.errors}));
  const steady = samples.slice(1);
  console.log(JSON.stringify({num_frames: numFrames, cold_first_frame_s: coldFirstFrameS,
                              cold_page_index_loaded_s: cold.index / 1000, cold_page_first_frame_s: cold.first / 1000,
                              cold_timings_ms: cold.timings, first_frame_s: firstFrameS,
                              page_index_loaded_s: state.indexMs / 1000, page_first_frame_s: state.firstMs / 1000,
                              draws_per_s_median: steady.sort((a, b) => a - b)[Math.floor(steady.length / 2)],
                              draws_per_s_min: Math.min(...steady), frame_after_play: state.frameA,
                              animation_frames_waiting_for_data: state.waiting, errors: state.errors}));
} finally {
  await browser.close();
  fs.rmSync(profile, {recursive: true, force: true});
}
