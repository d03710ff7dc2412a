// RaySuite video stream viewer, main thread: the WebSocket, the protocol's
// framing, mouse input, and one of two sinks for the pictures:
//  - WebCodecs (default where VideoDecoder exists): worker.js decodes the
//    Annex B stream and draws onto this page's canvas through an OffscreenCanvas;
//  - Media Source Extensions (?mode=mse, or no WebCodecs): the server sends
//    fragmented MP4, played by a <video> kept at the live edge.
// WebCodecs exists only in secure contexts (https, or http on localhost), so a
// page opened over plain http from another host falls back to MSE.
'use strict';

(() => {
  const MAGIC = 0x53565352;  // "RSVS"
  const VERSION = 1;
  const HEADER = 12;
  const Type = { Hello: 1, Config: 2, TileFrame: 3, InputEvent: 4, KeyFrameRequest: 5, Stats: 6, Bye: 7 };
  const TileFlag = { Key: 1, Unchanged: 2, Resized: 4 };
  const Input = { Press: 1, Release: 2, Move: 3, Wheel: 4 };
  const TILE_HEADER = 8 + 2 + 1 + 4 * 8;  // frameNumber, tileIndex, flags, four stage times
  // What a server may announce, as the native client checks it: payload
  // bounds per type (StreamProtocol.cpp) and the largest view; beyond them
  // the page refuses the stream before sizing a canvas or a video by it.
  const MAX_PAYLOAD = { 2: 1024, 3: 64 << 20, 6: 16384, 7: 1024 };  // Config, TileFrame, Stats, Bye
  const MAX_SIDE = 16384;
  const MAX_VIEW_PIXELS = 8192 * 8192;
  const MOVE_INTERVAL_MS = 10;
  const MSE_LIVE_SLACK_S = 0.1;

  const params = new URLSearchParams(location.search);
  const token = params.get('token') || '';
  const hasWebCodecs = typeof VideoDecoder === 'function' && typeof OffscreenCanvas === 'function' &&
    typeof HTMLCanvasElement.prototype.transferControlToOffscreen === 'function';

  const view = document.getElementById('view');
  const canvas = document.getElementById('canvas');
  const statusLine = document.getElementById('status');

  // Test and debugging hooks.
  const state = window.raysuite = {
    framesShown: 0,
    lastFrameNumber: -1,
    mode: params.get('mode') === 'mse' || !hasWebCodecs ? 'mse' : 'webcodecs',
    decoder: '',
    encoder: '',
    viewWidth: 0,
    viewHeight: 0,
    latencyMs: NaN,
    connected: false,
    closedReason: '',
    lastError: '',
    log: [],  // the last lines of this page's (and its worker's) log
    snapshot: () => sink ? sink.snapshot() : Promise.reject(new Error('not streaming yet')),
    details: () => sink && sink.details ? sink.details() : null,  // the sink's own state
  };

  function log(level, text) {
    const line = `${new Date().toISOString().slice(11, 23)} ${level} ${text}`;
    state.log.push(line);
    if (state.log.length > 200) state.log.shift();
    if (level === 'error') state.lastError = text;
    (level === 'error' ? console.error : level === 'warn' ? console.warn : console.log)('raysuite: ' + text);
  }
  if (params.get('mode') === 'webcodecs' && !hasWebCodecs) {
    log('warn', 'WebCodecs was asked for but is missing (needs a secure context: https or localhost); using MSE');
  }

  // ---- protocol ------------------------------------------------------------

  const encoder = new TextEncoder();
  const decoder = new TextDecoder();

  function frame(type, payload) {
    const bytes = new Uint8Array(HEADER + payload.length);
    const v = new DataView(bytes.buffer);
    v.setUint32(0, MAGIC, true);
    v.setUint16(4, VERSION, true);
    v.setUint16(6, type, true);
    v.setUint32(8, payload.length, true);
    bytes.set(payload, HEADER);
    return bytes;
  }

  function concat(parts) {
    const out = new Uint8Array(parts.reduce((n, p) => n + p.length, 0));
    let at = 0;
    for (const p of parts) { out.set(p, at); at += p.length; }
    return out;
  }

  function protocolString(text) {
    const bytes = encoder.encode(text).slice(0, 256);
    const out = new Uint8Array(2 + bytes.length);
    new DataView(out.buffer).setUint16(0, bytes.length, true);
    out.set(bytes, 2);
    return out;
  }

  // Reads the payload that starts at `offset` of `buffer`.
  class Reader {
    constructor(buffer, offset) { this.v = new DataView(buffer); this.at = offset; }
    u8() { return this.v.getUint8(this.at++); }
    u16() { const x = this.v.getUint16(this.at, true); this.at += 2; return x; }
    u32() { const x = this.v.getUint32(this.at, true); this.at += 4; return x; }
    u64() { const x = this.v.getBigUint64(this.at, true); this.at += 8; return Number(x); }
    i64() { const x = this.v.getBigInt64(this.at, true); this.at += 8; return Number(x); }
    f64() { const x = this.v.getFloat64(this.at, true); this.at += 8; return x; }
    string() {
      const n = this.u16();
      const s = decoder.decode(new Uint8Array(this.v.buffer, this.at, n));
      this.at += n;
      return s;
    }
  }

  function parseConfig(r) {
    const codec = r.u8();
    const c = { codec: codec === 1 ? 'hevc' : 'h264' };
    for (const k of ['viewWidth', 'viewHeight', 'tileX', 'tileY', 'tileWidth', 'tileHeight']) c[k] = r.u32();
    c.tileIndex = r.u16();
    c.tileCount = r.u16();
    c.encoderName = r.string();
    const bad = codec > 1 ? 'unknown codec ' + codec : configProblem(c);
    if (bad) throw new Error(bad);
    return c;
  }

  // Why the announced sizes cannot be right, or '' when they fit the bounds.
  function configProblem(c) {
    const side = (x) => x >= 1 && x <= MAX_SIDE;
    if (!side(c.viewWidth) || !side(c.viewHeight) || c.viewWidth * c.viewHeight > MAX_VIEW_PIXELS) {
      return `a view of ${c.viewWidth}x${c.viewHeight} exceeds this page's bound of ${MAX_VIEW_PIXELS} pixels`;
    }
    if (!side(c.tileWidth) || !side(c.tileHeight) || c.tileX + c.tileWidth > c.viewWidth ||
        c.tileY + c.tileHeight > c.viewHeight || c.tileCount < 1 || c.tileIndex >= c.tileCount) {
      return 'the tile does not fit the view';
    }
    return '';
  }

  // A server that announces impossible sizes: stop, and do not come back.
  function refuseServer(why) {
    log('error', 'refused the server: ' + why);
    state.closedReason = 'refused the server: ' + why;
    refused = true;
    if (socket) socket.close(1000, 'bad sizes');
  }

  function inputEvent(kind, event, delta) {
    const rect = view.getBoundingClientRect();
    const clamp = (x) => Math.min(2, Math.max(-1, x));  // the server's accepted range
    const b = event.buttons;  // DOM: 1 left, 2 right, 4 middle; protocol: 1 left, 2 middle, 4 right
    const payload = new Uint8Array(19);
    const v = new DataView(payload.buffer);
    v.setUint8(0, kind);
    v.setUint8(1, (b & 1) | (b & 4 ? 2 : 0) | (b & 2 ? 4 : 0));
    v.setUint8(2, (event.shiftKey ? 1 : 0) | (event.ctrlKey ? 2 : 0) | (event.altKey ? 4 : 0));
    v.setFloat32(3, clamp((event.clientX - rect.left) / rect.width), true);
    v.setFloat32(7, clamp((event.clientY - rect.top) / rect.height), true);
    v.setFloat32(11, delta || 0, true);
    v.setUint32(15, 0, true);
    return frame(Type.InputEvent, payload);
  }

  // ---- the sinks -----------------------------------------------------------

  function sizeView(config) {
    view.style.width = config.viewWidth + 'px';
    view.style.height = config.viewHeight + 'px';
  }

  function toBase64(bytes) {
    let text = '';
    for (let i = 0; i < bytes.length; i += 0x8000) {
      text += String.fromCharCode.apply(null, bytes.subarray(i, i + 0x8000));
    }
    return btoa(text);
  }

  // Lives as long as the page: a canvas can hand its control over only once.
  class WebCodecsSink {
    constructor() {
      this.worker = new Worker('worker.js');
      this.snapshots = new Map();
      this.nextSnapshot = 1;
      const offscreen = canvas.transferControlToOffscreen();
      this.worker.postMessage({ type: 'init', canvas: offscreen }, [offscreen]);
      this.worker.onmessage = (e) => this.onWorker(e.data);
      this.worker.onerror = (e) => log('error', 'worker: ' + e.message);
    }
    onWorker(m) {
      if (m.type === 'shown') {
        state.framesShown = m.framesShown;
        state.lastFrameNumber = m.frameNumber;
        if (m.latencyMs !== undefined) state.latencyMs = m.latencyMs;
      } else if (m.type === 'decoder') {
        state.decoder = m.name;
      } else if (m.type === 'keyframe') {
        send(frame(Type.KeyFrameRequest, new Uint8Array(0)));
      } else if (m.type === 'unsupported') {
        // Reconnect asking for fMP4: the browser's media stack may still play it.
        log('warn', `WebCodecs cannot decode ${m.codec}; switching to MSE`);
        this.worker.terminate();
        canvas.style.display = 'none';
        state.mode = 'mse';
        sink = new MseSink();
        restart('switching to MSE');
      } else if (m.type === 'snapshot') {
        const pending = this.snapshots.get(m.id);
        this.snapshots.delete(m.id);
        if (pending) {
          pending.resolve({ frameNumber: m.frameNumber, width: m.width, height: m.height,
            rgbaBase64: toBase64(new Uint8Array(m.pixels)) });
        }
      } else if (m.type === 'log') {
        log(m.level, 'worker: ' + m.text);
      }
    }
    config(c) {
      sizeView(c);
      this.worker.postMessage({ type: 'config', config: c });
    }
    tile(t) { this.worker.postMessage(t, [t.buffer]); }
    reset() { this.worker.postMessage({ type: 'reset' }); }
    snapshot() {
      return new Promise((resolve, reject) => {
        const id = this.nextSnapshot++;
        this.snapshots.set(id, { resolve, reject });
        this.worker.postMessage({ type: 'snapshot', id });
        setTimeout(() => {
          if (this.snapshots.delete(id)) reject(new Error('the worker did not answer the snapshot'));
        }, 5000);
      });
    }
  }

  // The codec string of the first sample entry (avcC / hvcC) in an fMP4 init segment.
  function codecFromInitSegment(bytes) {
    const v = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
    const type = (at) => String.fromCharCode(bytes[at + 4], bytes[at + 5], bytes[at + 6], bytes[at + 7]);
    // Where each box's children start, relative to the box.
    const children = { moov: 8, trak: 8, mdia: 8, minf: 8, stbl: 8, stsd: 16, avc1: 86, avc3: 86, hvc1: 86, hev1: 86 };
    const hex = (x) => x.toString(16).padStart(2, '0');
    function walk(begin, end) {
      for (let at = begin; at + 8 <= end;) {
        let size = v.getUint32(at);
        const name = type(at);
        if (size === 0) size = end - at;
        if (size === 1) size = Number(v.getBigUint64(at + 8));
        if (size < 8 || at + size > end) return null;
        if (name === 'avcC') {
          return 'avc1.' + hex(bytes[at + 9]) + hex(bytes[at + 10]) + hex(bytes[at + 11]);
        }
        if (name === 'hvcC') {
          const b = bytes[at + 9];
          return hevcCodecString(b >> 6, (b >> 5) & 1, b & 31, v.getUint32(at + 10),
            bytes.subarray(at + 14, at + 20), bytes[at + 20]);
        }
        if (children[name] !== undefined) {
          const found = walk(at + children[name], at + size);
          if (found) return found;
        }
        if (name === 'moof' || name === 'mdat') return null;  // past the init segment
        at += size;
      }
      return null;
    }
    return walk(0, bytes.length);
  }

  // ISO/IEC 14496-15 E.3: hvc1.<space><profile>.<compat reversed>.<tier><level>.<constraints>
  function hevcCodecString(space, tier, profile, compat, constraints, level) {
    let reversed = 0;
    for (let i = 0; i < 32; ++i) reversed = (reversed << 1 | (compat >>> i & 1)) >>> 0;
    const bytes = Array.from(constraints);
    while (bytes.length && bytes[bytes.length - 1] === 0) bytes.pop();
    return ['hvc1', ['', 'A', 'B', 'C'][space] + profile, reversed.toString(16), (tier ? 'H' : 'L') + level]
      .concat(bytes.map((x) => x.toString(16))).join('.');
  }

  // One per connection: the server starts a fresh fMP4 stream for each.
  class MseSink {
    constructor() {
      this.box = document.createElement('div');
      this.box.className = 'tile';
      this.video = document.createElement('video');
      this.video.muted = true;  // muted video may autoplay
      this.video.autoplay = true;
      this.video.playsInline = true;
      this.box.appendChild(this.video);
      view.appendChild(this.box);
      canvas.style.display = 'none';
      this.source = null;
      this.buffer = null;
      this.ops = [];  // appends and removes waiting, oldest first
      this.current = null;  // the one the SourceBuffer works on
      this.appended = [];  // {end, frameNumber, grabbedLocal}: what each append added
      this.waitForKey = false;
      this.sawInit = false;  // the first fragment carries the init segment
      this.configured = null;
      this.failed = false;
      this.closed = false;
      this.watchFrames();
    }
    config(c) {
      this.configured = c;
      sizeView(c);
      Object.assign(this.box.style, { left: c.tileX + 'px', top: c.tileY + 'px',
        width: c.tileWidth + 'px', height: c.tileHeight + 'px' });
    }
    tile(t) {
      if (this.failed) return;  // this browser cannot play the stream (logged)
      if (t.flags & TileFlag.Unchanged) {
        // The video keeps showing its last frame, which is this one's picture too.
        const last = this.appended[this.appended.length - 1];
        if (!this.ops.length && !this.current && last && state.lastFrameNumber === last.frameNumber) {
          state.lastFrameNumber = t.frameNumber;
        }
        return;
      }
      const data = new Uint8Array(t.buffer, t.offset);
      if (!this.source) this.open(data);
      if (this.waitForKey) {
        if (!(t.flags & TileFlag.Key)) return;
        this.waitForKey = false;
      }
      if (this.ops.length > 60) {
        // Two seconds behind: drop what waits and resume at a key frame.
        log('warn', `MSE: ${this.ops.length} fragments waiting; dropping them, asking for a key frame`);
        this.ops = this.ops.filter((op) => op.init);
        this.waitForKey = true;
        send(frame(Type.KeyFrameRequest, new Uint8Array(0)));
        return;
      }
      this.ops.push({ data, frameNumber: t.frameNumber, grabbedLocal: t.grabbedLocal, init: !this.sawInit });
      this.sawInit = true;
      this.pump();
    }
    open(init) {
      const codec = codecFromInitSegment(init) || 'avc1.64002a';
      const mime = `video/mp4; codecs="${codec}"`;
      state.decoder = 'MSE ' + codec;
      if (!MediaSource.isTypeSupported(mime)) log('error', `MSE: ${mime} is not supported by this browser`);
      this.source = new MediaSource();
      this.video.src = URL.createObjectURL(this.source);
      this.source.addEventListener('sourceopen', () => {
        try {
          this.buffer = this.source.addSourceBuffer(mime);
        } catch (e) {
          log('error', `MSE: addSourceBuffer(${mime}): ${e}`);
          this.failed = true;
          this.ops = [];
          return;
        }
        // 'sequence': the timeline simply continues, also across the new init
        // segment and restarted timestamps that follow a resize.
        this.buffer.mode = 'sequence';
        this.buffer.addEventListener('updateend', () => this.appendDone());
        this.buffer.addEventListener('error', () => log('error', 'MSE: SourceBuffer error'));
        this.pump();
      }, { once: true });
      this.video.addEventListener('error', () =>
        log('error', 'MSE: video error ' + (this.video.error && this.video.error.message)));
    }
    pump() {
      // `updating` turns false before 'updateend' runs: a tile arriving in between
      // must not start the next op (it would append one fragment twice).
      if (!this.buffer || this.current || this.buffer.updating || !this.ops.length) return;
      const op = this.current = this.ops.shift();
      try {
        if (op.remove) this.buffer.remove(op.remove[0], op.remove[1]);
        else this.buffer.appendBuffer(op.data);
      } catch (e) {
        log('error', 'MSE: ' + e);
        this.current = null;
      }
    }
    appendDone() {
      const op = this.current;
      this.current = null;
      const b = this.buffer.buffered;
      if (op && !op.remove && b.length) {
        this.appended.push({ end: b.end(b.length - 1), frameNumber: op.frameNumber, grabbedLocal: op.grabbedLocal });
        if (this.appended.length > 600) this.appended.splice(0, 300);
        if (this.appended.length === 1) this.video.play().catch((e) => log('warn', 'MSE: play(): ' + e));
        this.keepLive();
        // Keep the buffer short: nothing behind the playhead is ever shown again.
        if (this.appended.length % 150 === 0 && this.video.currentTime > 10) {
          this.ops.push({ remove: [0, this.video.currentTime - 5] });
        }
      }
      this.pump();
    }
    keepLive() {
      const b = this.buffer.buffered;
      const end = b.end(b.length - 1);
      if (end - this.video.currentTime > MSE_LIVE_SLACK_S) {
        // Into the last frame, not its end: seeking to the very end stalls.
        const n = this.appended.length;
        const last = n > 1 ? this.appended[n - 1].end - this.appended[n - 2].end : 0.02;
        this.video.currentTime = Math.max(b.start(b.length - 1), end - Math.min(0.05, last / 2));
      }
    }
    // Which frame the video shows (its media time maps back to an append).
    watchFrames() {
      if (typeof this.video.requestVideoFrameCallback !== 'function') {
        log('warn', 'MSE: no requestVideoFrameCallback; frame numbers are approximate');
        this.video.addEventListener('timeupdate', () => this.shown(this.video.currentTime, performance.now()));
        return;
      }
      const next = (now, meta) => {
        this.shown(meta.mediaTime, meta.expectedDisplayTime || now);
        if (!this.closed) this.video.requestVideoFrameCallback(next);
      };
      this.video.requestVideoFrameCallback(next);
    }
    frameAt(mediaTime) { return this.appended.find((x) => x.end > mediaTime + 1e-4); }
    shown(mediaTime, when) {
      const a = this.frameAt(mediaTime);
      state.framesShown += 1;
      if (a) {
        state.lastFrameNumber = a.frameNumber;
        state.latencyMs = performance.timeOrigin + when - a.grabbedLocal;
      }
    }
    details() {
      const v = this.video, b = this.buffer ? this.buffer.buffered : v.buffered;
      const ranges = [];
      for (let i = 0; i < b.length; ++i) ranges.push([b.start(i), b.end(i)]);
      return { paused: v.paused, readyState: v.readyState, currentTime: v.currentTime, buffered: ranges,
        waitingOps: this.ops.length, appended: this.appended.length, error: v.error && v.error.message };
    }
    reset() {
      this.closed = true;
      this.video.removeAttribute('src');
      this.video.load();
      this.box.remove();
    }
    snapshot() {
      const c = this.configured;
      if (!c || this.video.readyState < 2) return Promise.reject(new Error('no video frame yet'));
      const out = document.createElement('canvas');
      out.width = c.viewWidth;
      out.height = c.viewHeight;
      const ctx = out.getContext('2d', { willReadFrequently: true });
      ctx.fillStyle = '#000';
      ctx.fillRect(0, 0, out.width, out.height);
      // The frame at the playhead now: the last frame callback may be a frame behind.
      const at = this.frameAt(this.video.currentTime);
      const frameNumber = at ? at.frameNumber : state.lastFrameNumber;
      ctx.drawImage(this.video, 0, 0, c.tileWidth, c.tileHeight, c.tileX, c.tileY, c.tileWidth, c.tileHeight);
      const pixels = ctx.getImageData(0, 0, out.width, out.height).data;
      return Promise.resolve({ frameNumber, width: out.width, height: out.height,
        rgbaBase64: toBase64(new Uint8Array(pixels.buffer)) });
    }
  }

  // ---- the connection ------------------------------------------------------

  let socket = null;
  let sink = null;
  let clockOffset = Infinity;  // page clock minus server clock, ms (its minimum transit time)
  let reconnectDelay = 500;
  let refused = false;

  function send(bytes) {
    if (socket && socket.readyState === WebSocket.OPEN) socket.send(bytes);
  }

  function restart(why) {
    if (socket) {
      socket.onclose = null;
      socket.close(1000, why);
    }
    connect();
  }

  function connect() {
    if (!sink) sink = state.mode === 'webcodecs' ? new WebCodecsSink() : new MseSink();
    else if (sink instanceof MseSink && sink.closed) sink = new MseSink();
    const url = (location.protocol === 'https:' ? 'wss://' : 'ws://') + location.host + '/stream';
    state.closedReason = '';  // this connection's own, if it ends
    const ws = socket = new WebSocket(url);
    ws.binaryType = 'arraybuffer';
    ws.onopen = () => {
      const flags = state.mode === 'mse' ? 1 : 0;  // 1: fragmented MP4
      ws.send(frame(Type.Hello, concat([protocolString(token), protocolString('browser ' + state.mode),
        new Uint8Array([flags])])));
      log('info', `connected to ${url} (${state.mode})`);
    };
    ws.onmessage = (e) => onMessage(e.data);
    ws.onclose = (e) => {
      state.connected = false;
      state.closedReason = state.closedReason || `socket closed (${e.code})`;
      log('warn', 'stream closed: ' + state.closedReason);
      sink.reset();
      if (!refused) {
        setTimeout(connect, reconnectDelay);
        reconnectDelay = Math.min(10000, reconnectDelay * 2);
      }
    };
  }

  function onMessage(buffer) {
    const v = new DataView(buffer);
    if (buffer.byteLength < HEADER || v.getUint32(0, true) !== MAGIC || v.getUint16(4, true) !== VERSION ||
        v.getUint32(8, true) !== buffer.byteLength - HEADER) {
      log('error', 'malformed message from the server');
      return;
    }
    const type = v.getUint16(6, true);
    if (!(type in MAX_PAYLOAD) || buffer.byteLength - HEADER > MAX_PAYLOAD[type]) {
      refuseServer(`message type ${type} of ${buffer.byteLength - HEADER} bytes`);
      return;
    }
    const r = new Reader(buffer, HEADER);
    switch (type) {
      case Type.Stats: {
        const n = r.u16();
        for (let i = 0; i < n; ++i) {
          const name = r.string();
          const value = r.f64();
          if (name === 'accepted' && value === 1) {
            state.connected = true;
            state.closedReason = '';
            reconnectDelay = 500;
          }
        }
        break;
      }
      case Type.Config: {
        let c;
        try {
          c = parseConfig(r);
        } catch (e) {
          refuseServer(e.message);
          return;
        }
        state.encoder = c.encoderName;
        state.viewWidth = c.viewWidth;
        state.viewHeight = c.viewHeight;
        log('info', `config: view ${c.viewWidth}x${c.viewHeight}, tile ${c.tileWidth}x${c.tileHeight}` +
          ` at ${c.tileX},${c.tileY}, ${c.codec} from ${c.encoderName}`);
        sink.config(c);
        break;
      }
      case Type.TileFrame: {
        const received = performance.timeOrigin + performance.now();
        const t = { type: 'tile', frameNumber: r.u64(), tileIndex: r.u16(), flags: r.u8() };
        const grabbed = r.i64() / 1e6, converted = r.i64(), encoded = r.i64(), sent = r.i64() / 1e6;
        void converted; void encoded;
        clockOffset = Math.min(clockOffset, received - sent);
        t.grabbedLocal = grabbed + clockOffset;
        t.buffer = buffer;
        t.offset = HEADER + TILE_HEADER;
        sink.tile(t);
        break;
      }
      case Type.Bye: {
        state.closedReason = 'server said bye: ' + r.string();
        if (state.closedReason.includes('token')) refused = true;  // retrying will not help
        break;
      }
      default:
        log('warn', 'unexpected message type ' + type);
    }
  }

  // ---- input ---------------------------------------------------------------

  let lastMove = 0;
  let pendingMove = null;
  view.addEventListener('pointerdown', (e) => {
    view.setPointerCapture(e.pointerId);
    send(inputEvent(Input.Press, e));
    e.preventDefault();
  });
  view.addEventListener('pointermove', (e) => {
    if (!e.buttons) return;  // the server only needs drags
    const now = performance.now();
    if (now - lastMove < MOVE_INTERVAL_MS) {
      pendingMove = inputEvent(Input.Move, e);  // sent with the next move or the release
      return;
    }
    lastMove = now;
    pendingMove = null;
    send(inputEvent(Input.Move, e));
  });
  const release = (e) => {
    if (pendingMove) send(pendingMove);
    pendingMove = null;
    send(inputEvent(Input.Release, e));
  };
  view.addEventListener('pointerup', release);
  view.addEventListener('pointercancel', release);
  view.addEventListener('wheel', (e) => {
    // Steps of one notch, positive away from the user (as Qt's angleDelta / 120).
    const perStep = e.deltaMode === 1 ? 3 : e.deltaMode === 2 ? 1 : 100;
    send(inputEvent(Input.Wheel, e, -e.deltaY / perStep));
    e.preventDefault();
  }, { passive: false });
  view.addEventListener('contextmenu', (e) => e.preventDefault());

  setInterval(() => {
    const latency = Number.isFinite(state.latencyMs) ? `${state.latencyMs.toFixed(1)} ms` : '–';
    statusLine.textContent = `${state.connected ? 'streaming' : state.closedReason || 'connecting…'}` +
      ` | ${state.mode} ${state.decoder} | frames shown ${state.framesShown} (#${state.lastFrameNumber})` +
      ` | latency ${latency} | encoder ${state.encoder || '–'}` +
      (state.lastError ? `\nlast error: ${state.lastError}` : '');
  }, 250);

  connect();
})();
