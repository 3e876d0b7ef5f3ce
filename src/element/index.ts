/**
 * emoface web component: `import 'emoface/element'` registers `<emoface-head>`. See docs/embedding.md.
 * @packageDocumentation
 */
import { EmofaceHeadElement } from './element.js';

export { EmofaceHeadElement } from './element.js';
export type { EmofaceHeadEventMap, ExpressionEventDetail } from './events.js';
export { BUILTIN_HEADS, formatMood, headUrl, parseMood, parseTiming } from './attributes.js';
export { SharedStage, loadSharedHead, stage, type StageView } from './stage.js';

EmofaceHeadElement.define();
