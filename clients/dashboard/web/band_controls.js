// The target band's controls, one for every panel that has a band (a muscle's force in N, a
// limb's net torque in N m): the low and high fields, "Set band" (or Enter in either), "Start /
// Stop exercise", and the error line. With a storage key the band is kept in this browser, so a
// reload keeps the exercise's target.

function el(tag, cls, text) {
  const e = document.createElement(tag);
  if (cls) e.className = cls;
  if (text != null) e.textContent = text;
  return e;
}

// `band`: the panel's BandExercise; `unit` ('N', 'N m') labels the fields; `step` their
// arrows' step; `onChange` is called once a new band is set.
export function bandControls(band, { unit, step, storageKey = null, onChange = () => {} }) {
  const root = el('div', 'band-controls');
  const low = el('input'), high = el('input');
  low.type = high.type = 'number';
  low.className = 'band-low';
  high.className = 'band-high';
  low.placeholder = `low ${unit}`;  // the field's hint text (HTML placeholder attribute)
  high.placeholder = `high ${unit}`;
  low.step = high.step = String(step);
  const setButton = el('button', 'band-set', 'Set band');
  const exerciseButton = el('button', 'exercise primary', 'Start exercise');
  const error = el('span', 'error');
  root.append('target', low, '–', high, unit, setButton, exerciseButton, error);

  const setBand = (lo, hi) => {
    try {
      band.set(lo, hi);
      error.textContent = '';
      onChange();
      if (storageKey) {
        try { localStorage.setItem(storageKey, JSON.stringify([lo, hi])); } catch { /* private mode */ }
      }
    } catch (e) { error.textContent = e.message; }
  };
  setButton.onclick = () => setBand(parseFloat(low.value), parseFloat(high.value));
  for (const input of [low, high])
    input.addEventListener('keydown', (ev) => { if (ev.key === 'Enter') setButton.click(); });
  if (storageKey) {
    try {
      const saved = JSON.parse(localStorage.getItem(storageKey) ?? 'null');
      if (Array.isArray(saved) && saved.length === 2) {
        [low.value, high.value] = saved.map(String);
        setBand(saved[0], saved[1]);
      }
    } catch { /* nothing saved, or not ours */ }
  }
  exerciseButton.onclick = () => {
    if (band.running) { band.stop(); exerciseButton.textContent = 'Start exercise'; }
    else if (band.low == null) { error.textContent = 'set a band first'; }
    else { band.start(); exerciseButton.textContent = 'Stop exercise'; }
  };
  return root;
}
