// The hfa panel's script in viser's page (served by teleop/panel_gate.py as /hfa-panel.js).
// 1. Says so when the server stops or its control loop stops answering (viser only greys out).
// 2. Keeps the hotkeys live whatever has the focus (a dropdown, a slider, a button), except while
//    typing in a text field: the key goes to the page as if nothing had the focus.
(() => {
  const ALIVE_MS = 1500, STUCK_S = 5;
  let banner = null;
  function say(text) {
    if (banner === null) {
      banner = document.createElement("div");
      banner.id = "hfa-server-state";
      banner.setAttribute("role", "alert");
      banner.style.cssText = "position:fixed;top:0;left:50%;transform:translateX(-50%);z-index:100000;max-width:640px;" +
        "padding:10px 16px;background:#c92a2a;color:white;font:14px sans-serif;border-radius:0 0 6px 6px;";
      document.body.appendChild(banner);
    }
    banner.textContent = text;
    banner.hidden = text === "";
  }
  async function check() {
    try {
      const answer = await fetch("/hfa-alive", {cache: "no-store"});
      if (answer.status === 403) {
        say("This panel was restarted (or this link is old): open the address hfa panel printed, the one with ?token=.");
      } else if (!answer.ok) {
        say(`The panel server answers ${answer.status}: see its terminal.`);
      } else {
        const state = await answer.json();
        say(state.loop_age_s > STUCK_S
          ? `The panel's control loop has not gone round for ${Math.round(state.loop_age_s)} s: it is busy or stuck (see its terminal).`
          : "");
      }
    } catch (err) {
      say("The panel server has stopped: nothing pressed here reaches the robot. Start hfa panel again; it offers to resume this session.");
    }
  }
  window.addEventListener("load", () => { check(); setInterval(check, ALIVE_MS); });

  const TEXT_TYPES = new Set(["text", "number", "search", "email", "password", "url", "tel", ""]);
  function typing(el) {
    if (el.isContentEditable || el.tagName === "TEXTAREA") return true;
    if (el.getAttribute("role") === "combobox") return false;  // a dropdown (viser's are not searchable)
    return el.tagName === "INPUT" && !el.readOnly && TEXT_TYPES.has((el.getAttribute("type") || "").toLowerCase());
  }
  window.addEventListener("keydown", (event) => {
    const el = event.target;
    if (event.hfaForwarded || !(el instanceof HTMLElement) || el === document.body || typing(el)) return;
    if (event.ctrlKey || event.metaKey || event.altKey || !/^[0-9a-zA-Z]$/.test(event.key)) return;
    event.stopImmediatePropagation();
    event.preventDefault();
    el.blur();
    const copy = new KeyboardEvent("keydown", {key: event.key, code: event.code, shiftKey: event.shiftKey, bubbles: true, cancelable: true});
    copy.hfaForwarded = true;
    document.body.dispatchEvent(copy);
  }, true);
})();

// 3. Gives every input the name its label shows: viser's label points at the control's outer
//    element (a slider's is a hidden input), so screen readers and tests found no name.
(() => {
  function name() {
    for (const label of document.querySelectorAll("label")) {
      const row = label.closest(".mantine-Flex-root");
      if (row === null) continue;
      const text = label.innerText.trim();
      const inputs = row.querySelectorAll("input:not([type=hidden]), textarea, [role=slider], [role=combobox]");
      for (const input of inputs) {
        if (input.getAttribute("aria-label") !== text) input.setAttribute("aria-label", text);
      }
      const typed = [...inputs].find((i) => i.id && i.tagName !== "DIV");
      if (typed !== undefined && label.htmlFor !== typed.id) label.htmlFor = typed.id;
    }
  }
  let queued = false;
  new MutationObserver(() => {
    if (!queued) { queued = true; setTimeout(() => { queued = false; name(); }, 200); }
  }).observe(document.documentElement, {childList: true, subtree: true});
})();
