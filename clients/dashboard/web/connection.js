// The WebSocket to myofem-dashboard: connects, reconnects by itself (backoff 0.25 s -> 4 s)
// when the bridge restarts, and hands each message to the callbacks: JSON objects to
// onMessage, binary mesh messages (ArrayBuffer) to onBinary.

export const SUBPROTOCOL = 'myofem-dashboard.v1';

export class Connection {
  constructor({ onMessage, onBinary, onState }) {
    this.onMessage = onMessage;
    this.onBinary = onBinary;
    this.onState = onState;  // ('connected' | 'disconnected', retryInMs)
    this.backoffMs = 250;
    this.connects = 0;
    const token = new URLSearchParams(location.search).get('token');
    const scheme = location.protocol === 'https:' ? 'wss:' : 'ws:';
    this.url = `${scheme}//${location.host}/ws` + (token ? `?token=${encodeURIComponent(token)}` : '');
  }

  open() {
    const ws = new WebSocket(this.url, SUBPROTOCOL);
    ws.binaryType = 'arraybuffer';
    ws.onopen = () => {
      this.backoffMs = 250;
      this.connects += 1;
      this.onState('connected', 0);
    };
    ws.onmessage = (ev) => {
      if (typeof ev.data === 'string') {
        let msg;
        try { msg = JSON.parse(ev.data); } catch { return; }  // not ours: ignore, keep going
        this.onMessage(msg);
      } else {
        this.onBinary(ev.data);
      }
    };
    ws.onclose = () => {
      const wait = this.backoffMs;
      this.backoffMs = Math.min(4000, this.backoffMs * 2);
      this.onState('disconnected', wait);
      setTimeout(() => this.open(), wait);
    };
    ws.onerror = () => ws.close();
    this.ws = ws;
  }
}
