// crashcalc workbench: what is typed and clicked into a grid is not lost (issue 15).
//
// Streamlit's grids (glide-data-grid, Streamlit 1.68) lose input in two ways this script mends; Streamlit has
// no option for either:
// 1. A key typed into a selected cell opens the cell's editor, which mounts a moment later: the keys typed
//    meanwhile went to the grid and were lost ("0.05" became 5). While a key typed into a grid has opened an
//    editor that has not appeared yet, the next printable keys are held, and put into the editor as soon as
//    it appears; an Enter or Tab typed meanwhile is pressed in the editor once it holds them. What is held is
//    dropped after HOLD_MS. Other keys (arrows, Escape) are left alone.
// 2. After a choice from a cell's list, the grid may take the next click on another cell only as a click back
//    into the grid: the cell is not selected, and what is typed next goes to the list's cell. When a click on
//    a grid within CLICK_MS of such a choice leaves the selection where it was, the click is given again.
// Nothing else is changed: a key typed while an editor has the focus goes to it as usual.
(() => {
  if (window.__crashcalcGridKeys) return;
  window.__crashcalcGridKeys = true;
  const HOLD_MS = 1200;
  const CLICK_MS = 4000;
  const EDITOR = 'input.gdg-input, textarea.gdg-input';
  const editor = () => document.querySelector(EDITOR);
  const inGrid = (el) => el && el.closest && el.closest('[data-testid="stDataFrame"]');
  let held = null;                                  // {text, t}: printable keys typed before the editor showed

  const put = (input, text) => {
    const proto = input.tagName === 'TEXTAREA' ? HTMLTextAreaElement.prototype : HTMLInputElement.prototype;
    Object.getOwnPropertyDescriptor(proto, 'value').set.call(input, text);
    input.dispatchEvent(new Event('input', {bubbles: true}));
    try { input.setSelectionRange(text.length, text.length); } catch (e) { /* a field without a caret */ }
  };

  const KEY_CODES = {Enter: 13, Tab: 9};
  const press = (input, key) => setTimeout(() => input.dispatchEvent(new KeyboardEvent('keydown', {
    key, code: key, keyCode: KEY_CODES[key], which: KEY_CODES[key], bubbles: true, cancelable: true})), 0);
  const swallow = (ev) => { ev.preventDefault(); ev.stopImmediatePropagation(); };

  document.addEventListener('keydown', (ev) => {
    if (ev.ctrlKey || ev.metaKey || ev.altKey || ev.isComposing) return;
    const printable = ev.key.length === 1;
    const ends = ev.key === 'Enter' || ev.key === 'Tab';
    if (!printable && !ends) return;
    if (held && Date.now() - held.t > HOLD_MS) held = null;
    const open = editor();
    if (open && document.activeElement === open) { held = null; return; }       // typing into an editor
    if (!inGrid(ev.target)) return;
    if (open) {                                     // the editor shows but has not the focus yet
      open.focus();
      if (printable) put(open, open.value + ev.key);
      else press(open, ev.key);
      swallow(ev);
      return;
    }
    if (!held) {                                    // this key opens the editor (glide takes it as the first)
      if (printable) held = {text: ev.key, key: null, t: Date.now()};
      return;
    }
    if (held.key) { swallow(ev); return; }          // after an Enter or Tab: nothing more until it is pressed
    if (printable) held.text += ev.key;
    else held.key = ev.key;
    swallow(ev);
  }, true);

  new MutationObserver(() => {
    const input = editor();
    if (!input || !held) return;
    const h = held;
    held = null;
    if (Date.now() - h.t > HOLD_MS) return;
    input.focus();
    if (h.text.length > 1) put(input, h.text);      // glide has the first key itself
    if (h.key) press(input, h.key);
  }).observe(document.body, {childList: true, subtree: true});

  let chosen = 0;                                   // when an option of a grid cell's list was last clicked
  const selected = (grid) => {
    const td = grid.querySelector('td[aria-selected="true"]');
    return td ? td.id : null;
  };
  document.addEventListener('click', (ev) => {     // an option of a grid cell's list (its menu is portalled)
    if (ev.target.closest && ev.target.closest('[role="option"]') && document.querySelector('.glide-select')) {
      chosen = Date.now();
    }
  }, true);
  document.addEventListener('pointerup', (ev) => {
    if (!ev.isTrusted || !chosen || Date.now() - chosen > CLICK_MS) return;
    const grid = inGrid(ev.target);
    if (!grid) return;
    chosen = 0;
    const surface = ev.target;                      // glide's scroller, over its canvas, takes the pointer
    const before = selected(grid);
    const at = {clientX: ev.clientX, clientY: ev.clientY, bubbles: true, cancelable: true, pointerId: 1,
                pointerType: 'mouse', isPrimary: true, button: 0};
    setTimeout(() => {
      if (editor() || selected(grid) !== before) return;           // the click was taken: nothing to do
      surface.dispatchEvent(new PointerEvent('pointerdown', {...at, buttons: 1}));
      surface.dispatchEvent(new PointerEvent('pointerup', {...at, buttons: 0}));
      surface.dispatchEvent(new MouseEvent('click', at));
      const canvas = grid.querySelector('canvas[tabindex]');     // a click given again does not move the focus
      if (canvas) canvas.focus();
    }, 120);
  }, true);
})();
