// Re-exports the few engine and study pieces the render command needs, so both of its halves (Node and page)
// use the same clock and data.
export { PAPER_TIMING, defaultExpressions } from '../engine/index.js';
export { midHold } from '../study/stimulus.js';
