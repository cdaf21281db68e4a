"""The survey page in headless Chromium, from a file URL: three scripted raters answer every
set (one of them closing the page half-way), export, and ``study report`` reproduces the
hand computation from the exported files. Skipped where Debian's chromium and
chromium-driver are not installed."""

import json
import shutil
import time

import pytest

from tests.conftest import cli
from tests.study.conftest import EXPECTED, RATERS, displayed_ranks

webdriver = pytest.importorskip("selenium.webdriver")
from selenium.webdriver.chrome.service import Service  # noqa: E402
from selenium.webdriver.common.by import By  # noqa: E402
from selenium.webdriver.support.ui import Select  # noqa: E402

CHROMIUM, CHROMEDRIVER = shutil.which("chromium"), shutil.which("chromedriver")
pytestmark = pytest.mark.skipif(not (CHROMIUM and CHROMEDRIVER),
                                reason="needs Debian's chromium and chromium-driver packages")


def browser(profile, downloads):
    """Headless Chromium with its own profile (its own localStorage) and download folder."""
    options = webdriver.ChromeOptions()
    options.binary_location = CHROMIUM
    for flag in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
                 "--disable-component-update", "--disable-sync", "--no-first-run", "--window-size=1300,1000",
                 f"--user-data-dir={profile}"):
        options.add_argument(flag)
    options.add_experimental_option("prefs", {"download.default_directory": str(downloads),
                                              "download.prompt_for_download": False})
    return webdriver.Chrome(service=Service(CHROMEDRIVER), options=options)


def shown_set(driver, key):
    """The key's entry of the set on screen, read off its first picture's file name."""
    src = driver.find_element(By.CSS_SELECTOR, "#images img").get_attribute("src")
    return next(s for s in key["sets"] if src.endswith(s["images"][0]))


def place(driver, ranks):
    for criterion, places in ranks.items():
        for k, rank in enumerate(places):
            Select(driver.find_element(By.ID, f"rank-{criterion}-{k}")).select_by_value(str(rank))


def downloaded(folder, timeout=20.0):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        files = [p for p in folder.glob("*.json")]
        if files and not list(folder.glob("*.crdownload")):
            return files
        time.sleep(0.1)
    raise AssertionError(f"no answers file downloaded into {folder}")


@pytest.fixture(scope="module")
def study(study_runs, tmp_path_factory):
    out = tmp_path_factory.mktemp("page-study")
    result = cli("study", "make", *study_runs, "--scenes", 2, "--out", out)
    assert result.returncode == 0, result.stderr
    return out, json.loads((out / "key.json").read_text())


def answer_all(driver, url, key, rater, close_half_way=False):
    driver.get(url)
    driver.find_element(By.ID, "start").click()
    assert "Please enter your participant id." in driver.find_element(By.ID, "begin-problem").text
    driver.find_element(By.ID, "participant").send_keys(rater)
    driver.find_element(By.ID, "start").click()
    for done in range(len(key["sets"])):
        assert driver.find_element(By.ID, "set-title").text == f"Room {done + 1} of {len(key['sets'])}"
        entry = shown_set(driver, key)
        ranks = displayed_ranks(rater, key["sets"].index(entry), entry["order"])
        next_button = driver.find_element(By.ID, "next")
        # The same place twice is no ranking: Next stays closed until each row is a permutation.
        place(driver, {"rationality": [1] * len(entry["order"])})
        assert not next_button.is_enabled()
        assert driver.find_element(By.ID, "state-rationality").text == "place 1 given more than once"
        place(driver, ranks)
        assert next_button.is_enabled()
        if close_half_way and done == 1:
            driver.get(url)  # the page closed and opened again: the answers and this set's places remain
            assert "1 of 2 rooms ranked" in driver.find_element(By.ID, "resume-count").text
            driver.find_element(By.ID, "continue").click()
            assert shown_set(driver, key) == entry
            kept = {c: [int(Select(driver.find_element(By.ID, f"rank-{c}-{k}")).first_selected_option.text)
                        for k in range(len(entry["order"]))] for c in ranks}
            assert kept == ranks
            next_button = driver.find_element(By.ID, "next")
        time.sleep(0.05)  # a time per set above zero
        next_button.click()
    assert driver.find_element(By.ID, "done").is_displayed()
    driver.find_element(By.ID, "export").click()


def test_scripted_raters_answer_every_set_in_the_browser_and_the_report_is_the_hand_computed_one(study,
                                                                                                  tmp_path):
    out, key = study
    url = (out / "index.html").as_uri() + "?rater=scripted"
    files = []
    for n, rater in enumerate(RATERS):
        downloads = tmp_path / f"downloads-{n}"
        driver = browser(tmp_path / f"profile-{n}", downloads)
        try:
            answer_all(driver, url, key, rater, close_half_way=n == 0)
            [exported] = downloaded(downloads)
            errors = [e for e in driver.get_log("browser") if e["level"] == "SEVERE"]
            assert errors == []
        finally:
            driver.quit()
        answers = json.loads(exported.read_text())
        assert exported.name == f"answers-{rater}-{key['study']}.json"
        assert answers["format"] == "haisor-study-answers/1" and answers["study"] == key["study"]
        assert answers["participant"] == rater and answers["rater"] == "scripted" and answers["sets_shown"] == 2
        assert sorted(a["id"] for a in answers["sets"]) == ["s001", "s002"]
        for a in answers["sets"]:
            entry = next(s for s in key["sets"] if s["id"] == a["id"])
            assert a["set"] == entry["set"] and 0 < a["seconds"] < 600
            assert a["rankings"] == displayed_ranks(rater, key["sets"].index(entry), entry["order"])
        files.append(exported)
    result = cli("study", "report", *files, "--key", out / "key.json", "--out", tmp_path / "report",
                 "--reference", "heuristic")
    assert result.returncode == 0, result.stderr
    text = (tmp_path / "report" / "report.md").read_text()
    assert "**Scripted raters, not people.** 3 of the 3 participants" in text
    generator = key["groups"][0]["generator"]
    for criterion, title in (("rationality", "Rationality"), ("affordance", "Human Affordance")):
        expected = EXPECTED[criterion]
        chi2, p = expected["friedman"]
        assert (f"| {generator} | Bedroom | {title} | 3 | 6 | 3 | 2 | {expected['kendalls_w']:.3f} | {chi2:.2f} | "
                f"{p:.3g} |") in text
        for method, (difference, p) in expected["versus"].items():
            name = "Original (input)" if method == "input" else method
            assert f"| {generator} | Bedroom | {title} | {name} | {difference:+.2f} | 6 | {p:.3g} |" in text
    rows = {line.split(" | ")[1]: line for line in text.splitlines() if line.startswith(f"| {generator} | ")
            and line.count("|") == 5}
    for method, name in zip(("input", "random", "heuristic"), ("Original (input)", "random", "heuristic")):
        cells = rows[name].strip("| ").split(" | ")[2:]
        means = [float(c.strip("*").split(" ")[0]) for c in cells]
        assert means == pytest.approx([EXPECTED[c]["scores"][method] for c in ("rationality", "affordance")], abs=0.005)
