// The golden/actual comparison of `ashlight test --html` (see docs/render-tests.md).
// The slider uncovers the actual image from the right over the golden; the button shows
// one image whole, then the other. Opened with #self-test, the page checks itself and
// writes what it found into <pre id="self-test"> (the CI's headless browser reads it).
"use strict";

function showSplit(compare, percent) {
  const actual = compare.querySelector("img.actual");
  const label = compare.querySelector(".showing");
  actual.style.clipPath = "inset(0 0 0 " + percent + "%)";
  compare.querySelector("input.slider").value = String(percent);
  label.textContent =
    percent >= 100 ? "golden" : percent <= 0 ? "actual" : "golden | actual";
}

function toggle(compare) {
  const showingGolden = compare.querySelector("input.slider").value === "100";
  showSplit(compare, showingGolden ? 0 : 100);
}

for (const compare of document.querySelectorAll(".compare")) {
  const slider = compare.querySelector("input.slider");
  slider.addEventListener("input", () => showSplit(compare, Number(slider.value)));
  compare.querySelector("button.toggle").addEventListener("click", () => toggle(compare));
  showSplit(compare, Number(slider.value));
}

function selfTest() {
  const found = { images: 0, broken: [], compares: 0, toggles: [] };
  for (const img of document.querySelectorAll("img")) {
    found.images += 1;
    if (!img.complete || img.naturalWidth === 0) found.broken.push(img.alt);
  }
  for (const compare of document.querySelectorAll(".compare")) {
    found.compares += 1;
    const name = compare.dataset.test;
    const button = compare.querySelector("button.toggle");
    const label = compare.querySelector(".showing");
    const actual = compare.querySelector("img.actual");
    button.click();
    const first = [label.textContent, actual.style.clipPath];
    button.click();
    const second = [label.textContent, actual.style.clipPath];
    found.toggles.push({ name, first, second });
  }
  document.getElementById("self-test").textContent = JSON.stringify(found);
}

if (location.hash === "#self-test") window.addEventListener("load", selfTest);
