// Start page until the viewer lands: lists the ten expressions and their Table 1 vectors at intensity 2.4.
import { EXPRESSION_IDS, expressionVectors } from '../engine/index.js';

const out = document.getElementById('out');
if (out) {
  out.textContent = EXPRESSION_IDS.map(
    (id) => `${id}: ${JSON.stringify(expressionVectors(id, 2.4).LipCornerLeft)}`,
  ).join('\n');
}
