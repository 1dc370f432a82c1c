// The course site's widget renderer: draws the tutorials' figure sliders (hrl_edu.widgets.figure_slider, a VBox of
// a slider and an Image) from the widget state the executed notebook saved in the page. It is served from the site
// itself, so the figures show with the network off. A static page has no Python kernel: the slider shows the value
// the figure was drawn for and is disabled; run the notebook in JupyterLab (make lab) to drag it.
(function () {
  "use strict";
  const STATE = "application/vnd.jupyter.widget-state+json";
  const VIEW = "application/vnd.jupyter.widget-view+json";

  function models() {
    const tag = document.querySelector('script[type="' + STATE + '"]');
    if (!tag) return {};
    try { return JSON.parse(tag.textContent).state || {}; } catch (e) { return {}; }
  }

  function ref(id) { return String(id).replace(/^IPY_MODEL_/, ""); }

  function imageSrc(model) {
    const buf = (model.buffers || []).find((b) => (b.path || []).join(".") === "value");
    if (!buf) return null;
    const format = (model.state && model.state.format) || "png";
    return "data:image/" + format + ";base64," + buf.data;
  }

  function render(id, all) {
    const model = all[ref(id)];
    if (!model) return null;
    const s = model.state || {};
    const name = model.model_name || "";
    if (name === "VBoxModel" || name === "HBoxModel") {
      const box = document.createElement("div");
      box.className = "hrl-widget-box " + (s._dom_classes || []).join(" ");
      box.style.display = "flex";
      box.style.flexDirection = name === "VBoxModel" ? "column" : "row";
      for (const child of s.children || []) {
        const el = render(child, all);
        if (el) box.appendChild(el);
      }
      return box;
    }
    if (name === "ImageModel") {
      const src = imageSrc(model);
      if (!src) return null;
      const img = document.createElement("img");
      img.src = src;
      img.className = (s._dom_classes || []).join(" ");
      img.alt = "figure drawn for the slider's value";
      return img;
    }
    if (/SliderModel$/.test(name)) {
      const row = document.createElement("div");
      row.className = "hrl-widget-slider " + (s._dom_classes || []).join(" ");
      const label = document.createElement("label");
      const options = s._options_labels;                       // SelectionSlider: labels and an index
      const shown = options ? options[s.index] : s.value;
      label.textContent = (s.description ? s.description + " " : "") + shown;
      const input = document.createElement("input");
      input.type = "range";
      input.disabled = true;
      input.min = options ? 0 : s.min;
      input.max = options ? options.length - 1 : s.max;
      input.step = options ? 1 : (s.step || "any");
      input.value = options ? s.index : s.value;
      const note = document.createElement("span");
      note.className = "hrl-widget-note";
      note.textContent = " (a static page: drag it in JupyterLab)";
      row.append(label, input, note);
      return row;
    }
    const other = document.createElement("span");
    other.textContent = "[" + name.replace(/Model$/, "") + " widget: run the notebook to use it]";
    return other;
  }

  function renderAll() {
    const all = models();
    for (const tag of document.querySelectorAll('script[type="' + VIEW + '"]')) {
      let view;
      try { view = JSON.parse(tag.textContent); } catch (e) { continue; }
      const el = render(view.model_id, all);
      if (el) tag.parentNode.insertBefore(el, tag.nextSibling);
    }
  }

  if (document.readyState === "loading") document.addEventListener("DOMContentLoaded", renderAll);
  else renderAll();
})();
