import { runStudy } from './app.js';
import './study.css';

const root = document.getElementById('app')!;
runStudy(root).catch((err: unknown) => {
  console.error(err);
  const p = document.createElement('p');
  p.setAttribute('role', 'alert');
  p.textContent = `Something went wrong: ${err instanceof Error ? err.message : String(err)}. Your answers so far are saved in this browser; reload the page to continue.`;
  root.replaceChildren(p);
});
