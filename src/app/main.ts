import { startViewer } from './viewer.js';
import './viewer.css';

startViewer().catch((err: unknown) => {
  console.error(err);
  const status = document.getElementById('status');
  if (status)
    status.textContent = `Could not start the viewer: ${err instanceof Error ? err.message : String(err)}`;
});
