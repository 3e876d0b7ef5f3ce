/**
 * emoface web component: `import 'emoface/element'` registers `<emoface-head>`. See docs/embedding.md.
 * @packageDocumentation
 */
import { EmofaceHeadElement } from './element.js';

export { EmofaceHeadElement, type EmofaceHeadEventMap, type ExpressionEventDetail } from './element.js';
export { BUILTIN_HEADS, formatMood, headUrl, parseMood, parseTiming } from './attributes.js';
export { SharedStage, loadSharedHead, stage, type StageView } from './stage.js';

EmofaceHeadElement.define();
