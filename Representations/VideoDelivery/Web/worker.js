// RaySuite video stream viewer, decoding worker: WebCodecs VideoDecoder on the
// Annex B stream (no `description`, so parameter sets travel in-band before
// every IDR), drawing each picture onto the page's canvas through the
// OffscreenCanvas it handed over. A 2d context, so snapshots can read it back.
'use strict';

const Flag = { Key: 1, Unchanged: 2, Resized: 4 };
const MAX_PENDING = 30;  // decodes in flight before we give up and resync
const MAX_FAILURES = 3;  // decoder errors in a row (no picture between) before we give up

let canvas = null;
let ctx = null;
let config = null;
let decoder = null;
let codec = '';
let waitingForKey = true;
let keyRequested = false;
// Frames handed to the decoder (or unchanged ones behind them), oldest first:
// an unchanged frame counts as shown only once the frame before it is drawn.
let pending = [];
let framesShown = 0;
let lastFrameNumber = -1;
const supported = new Map();  // codec string -> isConfigSupported's answer
let held = null;  // tiles that arrive while a codec's support is being asked
let failures = 0;

function post(message, transfer) { self.postMessage(message, transfer || []); }
function log(level, text) { post({ type: 'log', level, text }); }

self.onmessage = (e) => {
  const m = e.data;
  switch (m.type) {
    case 'init':
      canvas = m.canvas;
      ctx = canvas.getContext('2d', { alpha: false });
      break;
    case 'config': configure(m.config); break;
    case 'tile': tile(m); break;
    case 'reset': resetDecoder(false); break;
    case 'snapshot': snapshot(m.id); break;
  }
};

function configure(c) {
  config = c;
  if (canvas.width !== c.viewWidth || canvas.height !== c.viewHeight) {
    canvas.width = c.viewWidth;
    canvas.height = c.viewHeight;
    ctx.fillStyle = '#000';
    ctx.fillRect(0, 0, canvas.width, canvas.height);
  }
}

function requestKeyFrame() {
  if (keyRequested) return;
  keyRequested = true;
  post({ type: 'keyframe' });
  setTimeout(() => { keyRequested = false; }, 1000);  // ask again if none came
}

function resetDecoder(askForKey) {
  if (decoder && decoder.state !== 'closed') decoder.close();
  decoder = null;
  codec = '';
  pending = [];
  held = null;
  waitingForKey = true;
  if (askForKey) requestKeyFrame();
}

function openDecoder(codecString) {
  if (!decoder || decoder.state === 'closed') {
    decoder = new VideoDecoder({ output: onFrame, error: onError });
  }
  codec = codecString;
  decoder.configure({ codec, optimizeForLatency: true, hardwareAcceleration: 'no-preference' });
  post({ type: 'decoder', name: 'WebCodecs ' + codec });
}

function onError(e) {
  decoder = null;  // closed by the error
  if (e.name === 'NotSupportedError' || ++failures >= MAX_FAILURES) {
    log('error', `decoder error (${e.name}: ${e.message}); giving up on WebCodecs`);
    post({ type: 'unsupported', codec });
    return;
  }
  log('error', `decoder error (${e.name}: ${e.message}); waiting for a key frame`);
  resetDecoder(true);
}

// Asks once per codec string; the tiles meanwhile wait, then go through tile() again.
function checkSupport(codecString) {
  held = [];
  const config = { codec: codecString, optimizeForLatency: true, hardwareAcceleration: 'no-preference' };
  VideoDecoder.isConfigSupported(config).then((r) => r.supported, () => false).then((ok) => {
    supported.set(codecString, ok);
    const tiles = held || [];  // none if a reset came meanwhile
    held = null;
    if (!ok) {
      log('error', `this browser's WebCodecs cannot decode ${codecString}`);
      post({ type: 'unsupported', codec: codecString });
      return;
    }
    for (const t of tiles) tile(t);
  });
}

function tile(m) {
  if (held) {
    held.push(m);
    return;
  }
  if (m.flags & Flag.Unchanged) {
    if (pending.length) pending.push({ frameNumber: m.frameNumber, unchanged: true });
    else shown(m.frameNumber);
    return;
  }
  if (!config || !ctx) return;
  const data = new Uint8Array(m.buffer, m.offset);
  const key = (m.flags & Flag.Key) !== 0;
  if (waitingForKey && !key) {
    requestKeyFrame();
    return;
  }
  if (key) {
    const c = codecFromAnnexB(data, config.codec);
    if (c && !supported.has(c)) {
      checkSupport(c);
      held.push(m);
      return;
    }
    if (c && !supported.get(c)) return;  // reported already: the page switches to MSE
    if (c && (!decoder || c !== codec || (m.flags & Flag.Resized))) {
      openDecoder(c);
    } else if (!c && !decoder) {
      log('warn', 'key frame without a sequence parameter set');
      requestKeyFrame();
      return;
    }
    waitingForKey = false;
  }
  if (pending.length > MAX_PENDING) {
    log('warn', `decoder ${pending.length} frames behind; resyncing at a key frame`);
    resetDecoder(true);
    return;
  }
  pending.push({ frameNumber: m.frameNumber, grabbedLocal: m.grabbedLocal });
  try {
    // The frame number is the timestamp: it comes back with the picture.
    decoder.decode(new EncodedVideoChunk({ type: key ? 'key' : 'delta', timestamp: m.frameNumber, data }));
  } catch (e) {
    log('error', 'decode: ' + e);
    resetDecoder(true);
  }
}

function onFrame(frame) {
  const frameNumber = frame.timestamp;
  let entry = null;
  while (pending.length && !entry) {
    const p = pending.shift();
    if (!p.unchanged && p.frameNumber === frameNumber) entry = p;
  }
  if (config && (frame.displayWidth < config.tileWidth || frame.displayHeight < config.tileHeight)) {
    // A picture smaller than its tile: the server lies about sizes.
    log('error', `a ${frame.displayWidth}x${frame.displayHeight} picture for a ` +
      `${config.tileWidth}x${config.tileHeight} tile; not drawn`);
  } else if (config) {
    // The decoded picture may be one pixel larger (even padding): crop.
    const { tileX, tileY, tileWidth, tileHeight } = config;
    ctx.drawImage(frame, 0, 0, tileWidth, tileHeight, tileX, tileY, tileWidth, tileHeight);
  }
  frame.close();
  failures = 0;
  ++framesShown;
  shown(frameNumber, entry ? entry.grabbedLocal : undefined);
  while (pending.length && pending[0].unchanged) shown(pending.shift().frameNumber);
}

// `grabbedLocal`: the server's grab time on this page's clock, for drawn frames.
function shown(frameNumber, grabbedLocal) {
  lastFrameNumber = frameNumber;
  const m = { type: 'shown', frameNumber, framesShown };
  if (grabbedLocal !== undefined) m.latencyMs = performance.timeOrigin + performance.now() - grabbedLocal;
  post(m);
}

function snapshot(id) {
  const image = ctx.getImageData(0, 0, canvas.width, canvas.height);
  post({ type: 'snapshot', id, frameNumber: lastFrameNumber, width: image.width, height: image.height,
    pixels: image.data.buffer }, [image.data.buffer]);
}

// ---- codec strings from the in-band parameter sets --------------------------

function* nalUnits(data) {
  let start = -1;
  for (let i = 0; i + 2 < data.length; ++i) {
    if (data[i] === 0 && data[i + 1] === 0 && data[i + 2] === 1) {
      if (start >= 0) yield data.subarray(start, i);
      start = i + 3;
      i += 2;
    }
  }
  if (start >= 0 && start < data.length) yield data.subarray(start);
}

const hex2 = (x) => x.toString(16).padStart(2, '0');

function codecFromAnnexB(data, kind) {
  for (const nal of nalUnits(data)) {
    if (kind === 'h264' && (nal[0] & 0x1f) === 7 && nal.length >= 4) {
      // profile_idc, constraint flags, level_idc: the bytes after the NAL header.
      return 'avc1.' + hex2(nal[1]) + hex2(nal[2]) + hex2(nal[3]);
    }
    if (kind === 'hevc' && ((nal[0] >> 1) & 0x3f) === 33 && nal.length >= 16) {
      const r = unescapeRbsp(nal.subarray(2, 40));
      // After vps id / max sub layers / nesting (one byte): profile_tier_level.
      const compat = ((r[2] << 24) | (r[3] << 16) | (r[4] << 8) | r[5]) >>> 0;
      return hevcCodecString('hev1', r[1] >> 6, (r[1] >> 5) & 1, r[1] & 31, compat, r.subarray(6, 12), r[12]);
    }
  }
  return null;
}

// Drops the emulation prevention bytes (00 00 03 -> 00 00).
function unescapeRbsp(bytes) {
  const out = [];
  for (let i = 0, zeros = 0; i < bytes.length; ++i) {
    if (zeros >= 2 && bytes[i] === 3) { zeros = 0; continue; }
    zeros = bytes[i] === 0 ? zeros + 1 : 0;
    out.push(bytes[i]);
  }
  return Uint8Array.from(out);
}

// ISO/IEC 14496-15 E.3: <prefix>.<space><profile>.<compat reversed>.<tier><level>.<constraints>
function hevcCodecString(prefix, space, tier, profile, compat, constraints, level) {
  let reversed = 0;
  for (let i = 0; i < 32; ++i) reversed = (reversed << 1 | (compat >>> i & 1)) >>> 0;
  const bytes = Array.from(constraints);
  while (bytes.length && bytes[bytes.length - 1] === 0) bytes.pop();
  return [prefix, ['', 'A', 'B', 'C'][space] + profile, reversed.toString(16), (tier ? 'H' : 'L') + level]
    .concat(bytes.map((x) => x.toString(16))).join('.');
}
