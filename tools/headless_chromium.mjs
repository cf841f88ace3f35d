// headless_chromium.mjs: Debian's Chromium (or $CHROMIUM) started headless by puppeteer-core from
// viewer/node_modules, with the flags this machine's closed network needs (no background connections) and
// software WebGL. Shared by the viewer's browser test and its benchmark.
import {createRequire} from 'node:module';
import path from 'node:path';

const require =
    createRequire(path.join(path.dirname(new URL(import.meta.url).pathname), '..', 'viewer', 'package.json'));
const puppeteer = require('puppeteer-core');

export function launchChromium({userDataDir, viewport, extraArgs = []}) {
  return puppeteer.launch({
    executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
    headless: true,
    userDataDir,
    args: [
      '--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
      '--disable-background-networking', '--disable-component-update', '--disable-sync',
      '--use-angle=swiftshader', '--enable-unsafe-swiftshader', ...extraArgs
    ],
    defaultViewport: {...viewport, deviceScaleFactor: 1},
  });
}
