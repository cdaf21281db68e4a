// The ranking survey of a study made by `python -m haisor_bench study make`. It runs from a
// file URL or any static host: the sets come with index.html (window.STUDY), progress lives in
// the browser's localStorage, and the answers leave as one downloaded JSON file.
"use strict";

(function () {
  const ANSWERS_FORMAT = "haisor-study-answers/1";
  const study = window.STUDY;
  const storeKey = "haisor-study/" + study.study;
  const letters = "ABCDEFGHIJKLMNOPQRSTUVWXYZ";
  // Tests drive the page with scripted raters: their answers say so, and so does any report.
  const rater = new URLSearchParams(window.location.search).get("rater") === "scripted" ? "scripted" : "person";
  const $ = (id) => document.getElementById(id);

  let state = load();
  let shownAt = null; // when the current set was last shown, for its time

  function load() {
    try {
      return JSON.parse(window.localStorage.getItem(storeKey));
    } catch (e) {
      return null;
    }
  }

  function save() {
    if (state) window.localStorage.setItem(storeKey, JSON.stringify(state));
  }

  // The participant's order of the sets, drawn from their id: the same on every visit.
  function setOrder(participant) {
    let h = 2166136261;
    for (const c of participant) h = Math.imul(h ^ c.codePointAt(0), 16777619) >>> 0;
    const random = function () {
      h = (h + 0x6d2b79f5) >>> 0;
      let t = Math.imul(h ^ (h >>> 15), 1 | h);
      t = (t + Math.imul(t ^ (t >>> 7), 61 | t)) ^ t;
      return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
    };
    const order = study.sets.map((_, i) => i);
    for (let i = order.length - 1; i > 0; i--) {
      const j = Math.floor(random() * (i + 1));
      [order[i], order[j]] = [order[j], order[i]];
    }
    return order;
  }

  function currentSet() {
    return state.answers.length < state.order.length ? study.sets[state.order[state.answers.length]] : null;
  }

  function emptyDraft(set) {
    const rankings = {};
    for (const c of study.criteria) rankings[c.name] = set.images.map(() => null);
    return { set: set.set, rankings: rankings, seconds: 0 };
  }

  function isPermutation(ranks) {
    const seen = new Set(ranks);
    return ranks.every((r) => Number.isInteger(r) && r >= 1 && r <= ranks.length) && seen.size === ranks.length;
  }

  // The time spent on the current set, counted only while the page is visible.
  function banked() {
    if (shownAt !== null && state && state.draft) {
      const now = Date.now();
      state.draft.seconds += (now - shownAt) / 1000;
      shownAt = now;
    }
  }

  function show(section) {
    for (const id of ["welcome", "rate", "done"]) $(id).hidden = id !== section;
    $("export").hidden = !state;
    $("progress").textContent = state
      ? state.participant + ": " + state.answers.length + " of " + state.order.length + " rooms ranked"
      : "";
  }

  function welcome() {
    const questions = $("questions");
    questions.replaceChildren();
    for (const c of study.criteria) {
      const dt = document.createElement("dt");
      dt.textContent = c.title;
      const dd = document.createElement("dd");
      dd.textContent = c.question;
      questions.append(dt, dd);
    }
    $("resume").hidden = !state;
    $("begin").hidden = !!state;
    if (state) {
      $("resume-participant").textContent = state.participant;
      $("resume-count").textContent = state.answers.length + " of " + state.order.length + " rooms ranked";
    }
    show("welcome");
  }

  function start() {
    const participant = $("participant").value.trim();
    if (!participant) {
      $("begin-problem").textContent = "Please enter your participant id.";
      return;
    }
    state = { format: ANSWERS_FORMAT, study: study.study, participant: participant, rater: rater,
              started: new Date().toISOString(), order: setOrder(participant), answers: [], draft: null };
    save();
    next();
  }

  function next() {
    const set = currentSet();
    if (!set) {
      state.draft = null;
      save();
      shownAt = null;
      show("done");
      return;
    }
    if (!state.draft || state.draft.set !== set.set) state.draft = emptyDraft(set);
    save();
    drawSet(set);
    shownAt = document.visibilityState === "hidden" ? null : Date.now();
    show("rate");
    window.scrollTo(0, 0);
  }

  function drawSet(set) {
    $("set-title").textContent = "Room " + (state.answers.length + 1) + " of " + state.order.length;
    const images = $("images");
    images.replaceChildren();
    set.images.forEach((src, k) => {
      const figure = document.createElement("figure");
      const img = document.createElement("img");
      img.src = src;
      img.alt = "Version " + letters[k];
      const full = document.createElement("a"); // the picture at full size, in a new tab
      full.href = src;
      full.target = "_blank";
      full.append(img);
      const caption = document.createElement("figcaption");
      caption.textContent = letters[k];
      figure.append(caption, full);
      images.append(figure);
    });
    const table = $("rankings");
    table.replaceChildren();
    const head = table.insertRow();
    head.append(headCell("Rank each version: 1 is the best"));
    set.images.forEach((_, k) => head.append(headCell(letters[k])));
    head.append(headCell(""));
    for (const c of study.criteria) {
      const row = table.insertRow();
      const question = headCell("");
      question.className = "question";
      const title = document.createElement("b");
      title.textContent = c.title;
      question.append(title, document.createElement("br"), c.question);
      row.append(question);
      set.images.forEach((_, k) => {
        const select = document.createElement("select");
        select.id = "rank-" + c.name + "-" + k;
        select.setAttribute("aria-label", c.title + ": the place of version " + letters[k]);
        select.append(new Option("–", ""));
        for (let r = 1; r <= set.images.length; r++) select.append(new Option(String(r), String(r)));
        const given = state.draft.rankings[c.name][k];
        select.value = given === null ? "" : String(given);
        select.addEventListener("change", () => {
          state.draft.rankings[c.name][k] = select.value === "" ? null : Number(select.value);
          banked();
          save();
          check();
        });
        row.insertCell().append(select);
      });
      const status = row.insertCell();
      status.className = "state";
      status.id = "state-" + c.name;
    }
    check();
  }

  function headCell(text) {
    const th = document.createElement("th");
    th.textContent = text;
    return th;
  }

  // Next is open once every question's places are a permutation of 1 … m.
  function check() {
    let complete = true;
    for (const c of study.criteria) {
      const ranks = state.draft.rankings[c.name];
      const status = $("state-" + c.name);
      const placed = ranks.filter((r) => r !== null).length;
      if (isPermutation(ranks)) {
        status.textContent = "✓";
        status.className = "state ok";
        continue;
      }
      complete = false;
      status.className = "state problem";
      const twice = ranks.find((r, i) => r !== null && ranks.indexOf(r) !== i);
      status.textContent = twice !== undefined
        ? "place " + twice + " given more than once"
        : placed + " of " + ranks.length + " placed";
    }
    $("next").disabled = !complete;
    $("problem").textContent = complete ? "" : "Give every version a different place in each row.";
  }

  function submit() {
    const set = currentSet();
    if (!set || $("next").disabled) return;
    banked();
    state.answers.push({ set: set.set, id: set.id, rankings: state.draft.rankings,
                         seconds: Math.round(state.draft.seconds * 10) / 10 });
    state.draft = null;
    next();
  }

  function exportAnswers() {
    if (!state) return;
    banked();
    save();
    const answers = { format: ANSWERS_FORMAT, study: study.study, participant: state.participant, rater: state.rater,
                      started: state.started, exported: new Date().toISOString(), sets_shown: state.order.length,
                      user_agent: navigator.userAgent, sets: state.answers };
    const blob = new Blob([JSON.stringify(answers, null, 1) + "\n"], { type: "application/json" });
    const link = document.createElement("a");
    link.href = URL.createObjectURL(blob);
    link.download = "answers-" + state.participant.replace(/[^A-Za-z0-9_.-]+/g, "_") + "-" + study.study + ".json";
    document.body.append(link);
    link.click();
    link.remove();
    window.setTimeout(() => URL.revokeObjectURL(link.href), 10000);
  }

  function restart() {
    const ok = window.confirm("This deletes the answers of " + state.participant + " from this browser. " +
                              "Download them first if they are not sent yet. Delete them?");
    if (!ok) return;
    window.localStorage.removeItem(storeKey);
    state = null;
    welcome();
  }

  document.addEventListener("visibilitychange", () => {
    if (document.visibilityState === "hidden") {
      banked();
      shownAt = null;
      save();
    } else if (state && state.draft) {
      shownAt = Date.now();
    }
  });
  window.addEventListener("pagehide", () => { banked(); save(); });
  $("start").addEventListener("click", start);
  $("participant").addEventListener("keydown", (e) => { if (e.key === "Enter") start(); });
  $("continue").addEventListener("click", next);
  $("restart").addEventListener("click", restart);
  $("next").addEventListener("click", submit);
  $("export").addEventListener("click", exportAnswers);
  welcome();
})();
