import type { ServerResponse } from 'node:http';
import { setImmediate as nextTurn } from 'node:timers/promises';

/** Options of {@link streamChunks}. */
export interface StreamOptions {
  /**
   * Yield to the event loop (a macrotask turn: I/O and timers run) after this many bytes, however
   * fast the client reads, so participant requests are served during a long export (default 64 KiB).
   */
  readonly yieldEveryBytes?: number;
}

/**
 * Writes `chunks` to a response whose head is already written, with backpressure: after a write
 * the socket's buffer cannot take, it waits for 'drain', so memory stays bounded by one chunk plus
 * the socket's high-water mark whatever the export's size. Every `yieldEveryBytes` it gives the event
 * loop a turn. Stops pulling chunks when the client goes away (the generator's `return` runs, so its
 * `finally` blocks release what they hold). Ends the response when the chunks run out.
 *
 * Shared by every streaming export (JSON, CSV, and others that produce text chunks).
 * @returns whether the whole stream was written (false when the client disconnected).
 */
export async function streamChunks(
  res: ServerResponse,
  chunks: Iterable<string> | AsyncIterable<string>,
  o: StreamOptions = {},
): Promise<boolean> {
  const every = o.yieldEveryBytes ?? 64 * 1024;
  let closed = res.destroyed;
  const onClose = () => (closed = true);
  res.on('close', onClose);
  let sinceYield = 0;
  try {
    for await (const chunk of chunks) {
      if (closed) return false;
      if (chunk === '') continue;
      sinceYield += chunk.length;
      if (!res.write(chunk)) {
        await new Promise<void>((resolve) => {
          const done = () => {
            res.off('drain', done);
            res.off('close', done);
            resolve();
          };
          res.on('drain', done);
          res.on('close', done);
        });
      }
      // A fast client drains the socket without the event loop turning ('drain' comes on the next
      // tick): yield by bytes written, whatever the drains, so other requests are served meanwhile.
      if (sinceYield >= every) {
        await nextTurn();
        sinceYield = 0;
      }
    }
    if (closed) return false;
    res.end();
    return true;
  } finally {
    res.off('close', onClose);
  }
}
