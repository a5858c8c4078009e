// The gallery: group the cards by paper or by plant kind, and filter them as you type.
// Plain DOM, no library; without script the cards stay grouped by paper.
"use strict";
(() => {
  const root = document.getElementById("groups");
  const filter = document.getElementById("filter");
  const count = document.getElementById("filter-count");
  const noMatch = document.getElementById("no-match");
  const cards = Array.from(root.querySelectorAll(".card.scenario"));
  const sections = (by) => Array.from(root.querySelectorAll(`section.group[data-by="${by}"]`));

  function refresh() {
    const mode = root.dataset.mode;
    for (const s of root.querySelectorAll("section.group")) {
      const visible = s.querySelectorAll(".card.scenario:not([hidden])").length;
      s.hidden = s.dataset.by !== mode || visible === 0;
    }
    const shown = cards.filter((c) => !c.hidden).length;
    count.textContent = shown === cards.length ? `${cards.length} scenarios` : `${shown} of ${cards.length} scenarios`;
    noMatch.hidden = shown > 0;
  }

  function group(mode) {
    const attr = mode === "plant" ? "plant" : "paper";
    const target = new Map(sections(mode).map((s) => [s.dataset.key, s.querySelector(".cards")]));
    for (const c of cards) {
      const t = target.get(c.dataset[attr]);
      if (t) t.appendChild(c);
    }
    root.dataset.mode = mode;
    for (const [id, m] of [["by-paper", "paper"], ["by-plant", "plant"]]) {
      const b = document.getElementById(id);
      b.classList.toggle("on", m === mode);
      b.setAttribute("aria-pressed", String(m === mode));
    }
    refresh();
  }

  function apply() {
    const terms = filter.value.toLowerCase().split(/\s+/).filter(Boolean);
    for (const c of cards) {
      const text = c.dataset.text || "";
      c.hidden = !terms.every((t) => text.includes(t));
    }
    refresh();
  }

  document.getElementById("by-paper").addEventListener("click", () => group("paper"));
  document.getElementById("by-plant").addEventListener("click", () => group("plant"));
  filter.addEventListener("input", apply);
  apply();
})();
