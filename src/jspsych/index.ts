/**
 * `emoface/jspsych`: the study runner's trial as a jsPsych 8 plugin (`emoface-trial`) and a timeline
 * helper that expands a protocol in the study's seeded orders. `jspsych` is a peer dependency; the
 * styles are in `emoface/jspsych.css`: import it too.
 */
import './styles.css'; // the library build extracts it to dist-lib/jspsych.css

export {
  EmofaceTrialError,
  EmofaceTrialPlugin,
  checkParameters,
  type EmofaceTrialData,
  type EmofaceTrialParameters,
} from './plugin.js';
export {
  protocolTimeline,
  resolveTimelineProtocol,
  type EmofaceTimelineTrial,
  type ProtocolTimeline,
  type ProtocolTimelineOptions,
} from './timeline.js';
export {
  HEAD_CATALOGUE_URL,
  parseHeadCatalogue,
  type HeadIdentity,
  type Heads,
} from '../study/head-sample.js';
export {
  createServerBridge,
  type EmofaceServerBridge,
  type EmofaceServerOptions,
  type EmofaceTrialRow,
  type ServerBridgeOptions,
} from './server.js';
