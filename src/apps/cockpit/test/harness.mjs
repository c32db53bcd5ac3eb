// What the cockpit's tests share: free loopback ports, the programs run with their output
// kept, a failure list, and a sleep.
import { spawn } from 'node:child_process';
import dgram from 'node:dgram';
import net from 'node:net';

export const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

export function checker() {
  const failures = [];
  const check = (ok, what) => { if (!ok) { failures.push(what); console.error('FAIL', what); } };
  return { failures, check };
}

// A port free on 127.0.0.1 now ('udp' or 'tcp'); the programs bind it a moment later.
export async function freePort(kind) {
  if (kind === 'udp') {
    const s = dgram.createSocket('udp4');
    await new Promise((r) => s.bind(0, '127.0.0.1', r));
    const p = s.address().port; s.close(); return p;
  }
  const s = net.createServer();
  await new Promise((r) => s.listen(0, '127.0.0.1', r));
  const p = s.address().port; await new Promise((r) => s.close(r)); return p;
}

// The program with these arguments; exited resolves to its exit code and everything it printed.
export function run(program, args) {
  const p = spawn(program, args, { stdio: ['ignore', 'pipe', 'pipe'] });
  let out = '';
  p.stdout.on('data', (d) => { out += d; });
  p.stderr.on('data', (d) => { out += d; });
  return { p, exited: new Promise((resolve) => p.on('exit', (code) => resolve({ code, out }))) };
}

// A page's event stream from the cockpit at base: each event parsed and handed over as
// (type, data); stop() cuts it as a closed tab would.
export function stream(base, onEvent) {
  const controller = new AbortController();
  const done = (async () => {
    try {
      const r = await fetch(`${base}/api/events`, { signal: controller.signal });
      const reader = r.body.getReader();
      const decoder = new TextDecoder();
      let buffer = '';
      for (;;) {
        const { value, done: end } = await reader.read();
        if (end) break;
        buffer += decoder.decode(value, { stream: true });
        let cut;
        while ((cut = buffer.indexOf('\n\n')) >= 0) {
          const block = buffer.slice(0, cut); buffer = buffer.slice(cut + 2);
          const type = /^event: (.*)$/m.exec(block), data = /^data: (.*)$/m.exec(block);
          if (type && data) onEvent(type[1], JSON.parse(data[1]));
        }
      }
    } catch (e) { if (e.name !== 'AbortError') onEvent('error', { message: e.message }); }
  })();
  return { stop: () => controller.abort(), done };
}
