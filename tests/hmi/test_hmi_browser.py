"""The operator's page in a real browser (Debian's chromium, headless, through chromedriver).

A lockstep Wood-Berry loop runs with neurodmc-monitor --http. The page's numbers are
checked against the monitor's SQLite log, read here with Python's sqlite3; its actions are
checked by what the controller then published (the log's statuses, the plant's CVs).
Screenshots go to NEURODMC_HMI_SCREENSHOTS (default: the test's folder).
"""
import json
import os
import shutil
import tempfile

import pytest
from selenium import webdriver
from selenium.webdriver.chrome.options import Options
from selenium.webdriver.chrome.service import Service
from selenium.webdriver.common.by import By
from selenium.webdriver.support.ui import WebDriverWait

from hmi_loop import HmiLoop, wait_for

CHARTS = ["cv0", "cv1", "d0", "mv0", "mv1", "parts0", "parts1", "dud"]


@pytest.fixture(scope="module")
def loop():
    folder = tempfile.mkdtemp(prefix="neurodmc-hmi-")
    running = HmiLoop(os.environ["NEURODMC_BINARY_DIR"], os.environ["NEURODMC_SOURCE_DIR"], folder)
    try:
        running.wait_samples(300)
        yield running
    finally:
        running.stop()
    shutil.rmtree(folder, ignore_errors=True)


@pytest.fixture(scope="module")
def browser():
    options = Options()
    options.binary_location = shutil.which("chromium") or "/usr/bin/chromium"
    for argument in ["--headless=new", "--no-sandbox", "--disable-dev-shm-usage",
                     "--disable-gpu", "--window-size=1600,1400"]:
        options.add_argument(argument)
    driver = webdriver.Chrome(service=Service(shutil.which("chromedriver")), options=options)
    try:
        yield driver
    finally:
        driver.quit()


@pytest.fixture(scope="module")
def shots():
    folder = os.environ.get("NEURODMC_HMI_SCREENSHOTS") or tempfile.mkdtemp(prefix="neurodmc-hmi-shots-")
    os.makedirs(folder, exist_ok=True)
    return lambda driver, name: driver.save_screenshot(os.path.join(folder, name))


def open_loop_page(browser, loop, token=True):
    fragment = f"#token={loop.token}" if token else ""
    browser.get(f"{loop.url}loop?id={loop.loop_id}{fragment}")
    WebDriverWait(browser, 30).until(
        lambda d: len(d.execute_script("return (Hmi.drawn.cv0 || {rows: []}).rows")) >= 100)


def first(connection, sql, loop_id, seq):
    row = connection.execute(sql, (loop_id, seq)).fetchone()
    assert row is not None, f"the log has no row for sample {seq}: {sql}"
    return [json.loads(v) for v in row]


def logged_sample(connection, loop_id, seq):
    """Sample seq as the monitor joins it: the first measurement, action and disturbance,
    and the first accepted status."""
    (y,) = first(connection, "SELECT y FROM measurement WHERE loop_id=? AND seq=? ORDER BY rx LIMIT 1",
                 loop_id, seq)
    r, dud = first(connection, "SELECT setpoint, delta_u_disturbance FROM controller_status "
                   "WHERE loop_id=? AND seq=? ORDER BY accepted DESC, rx LIMIT 1", loop_id, seq)
    u, u_dmc, u_network = first(connection, "SELECT u, u_dmc, u_network FROM control_action "
                                "WHERE loop_id=? AND seq=? ORDER BY rx LIMIT 1", loop_id, seq)
    (d,) = first(connection, "SELECT d FROM disturbance WHERE loop_id=? AND seq=? ORDER BY rx LIMIT 1",
                 loop_id, seq)
    return {"cv0": [y[0], r[0]], "cv1": [y[1], r[1]], "d0": [d[0]], "mv0": [u[0]], "mv1": [u[1]],
            "parts0": [u_dmc[0], u_network[0]], "parts1": [u_dmc[1], u_network[1]], "dud": dud}


def check_drawn_against_log(browser, loop):
    """Every row of every trend equals the log's sample, exactly. Returns the rows' seqs."""
    drawn = browser.execute_script("return Hmi.drawn")
    seqs = drawn["cv0"]["seq"]
    assert len(seqs) >= 100
    with loop.log() as connection:
        times = dict(connection.execute(
            "SELECT seq, t FROM measurement WHERE loop_id=? AND seq BETWEEN ? AND ?",
            (loop.loop_id, min(seqs), max(seqs))).fetchall())
        for row, seq in enumerate(seqs):
            expected = logged_sample(connection, loop.loop_id, seq)
            for chart in CHARTS:
                assert drawn[chart]["seq"][row] == seq
                t, *values = drawn[chart]["rows"][row]
                assert t == times[seq], f"{chart} sample {seq}: time {t} != {times[seq]}"
                assert values == expected[chart], f"{chart} sample {seq}: {values} != {expected[chart]}"
    return seqs


def test_the_loop_list_links_to_the_loop_page(browser, loop, shots):
    browser.get(f"{loop.url}#token={loop.token}")
    link = WebDriverWait(browser, 30).until(
        lambda d: d.find_elements(By.CSS_SELECTOR, f"tr[data-loop='{loop.loop_id}'] a"))
    shots(browser, "loops.png")
    link[0].click()
    WebDriverWait(browser, 30).until(lambda d: d.find_element(By.ID, "title").text == loop.loop_id)
    assert browser.find_element(By.ID, "token").get_attribute("value") == loop.token


def test_the_page_shows_the_log_s_values(browser, loop, shots):
    open_loop_page(browser, loop)
    seqs = check_drawn_against_log(browser, loop)
    assert seqs == sorted(seqs) and len(set(seqs)) == len(seqs)
    # The table of the latest sample: its exact value (data-value) and the rounded text.
    # Read in one script: the table is redrawn as samples come.
    table = browser.execute_script("""
        const cells = {};
        for (const row of document.querySelectorAll('#latest tr')) {
          const td = row.querySelector('td.value');
          cells[row.dataset.signal] = [td.dataset.value, td.textContent];
        }
        return {seq: Number(document.getElementById('latest-seq').dataset.seq), cells};""")
    seq, cells = table["seq"], table["cells"]
    with loop.log() as connection:
        expected = logged_sample(connection, loop.loop_id, seq)
    for signal, value in [("y:x_D", expected["cv0"][0]), ("y:x_B", expected["cv1"][0]),
                          ("r:x_D", expected["cv0"][1]), ("u:reflux", expected["mv0"][0]),
                          ("u_network:steam", expected["parts1"][1]), ("d:feed", expected["d0"][0])]:
        exact, shown = cells[signal]
        assert float(exact) == value, signal
        assert float(shown) == pytest.approx(value, rel=1e-5), signal
    # The ISE per cycle drawn is the log's cycle_ise table.
    ise = browser.execute_script("return Hmi.drawn.ise.rows")
    assert ise, "no ISE per cycle drawn"
    with loop.log() as connection:
        for cycle, *values in ise:
            (logged,) = first(connection, "SELECT ise FROM cycle_ise WHERE loop_id=? AND cycle=?",
                              loop.loop_id, cycle)
            assert values == logged
    shots(browser, "loop_live.png")


def last_seq(loop):
    with loop.log() as connection:
        return connection.execute("SELECT max(seq) FROM controller_status WHERE loop_id=?",
                                  (loop.loop_id,)).fetchone()[0]


def statuses_after(loop, seq, column):
    with loop.log() as connection:
        return [v for (v,) in connection.execute(
            f"SELECT {column} FROM controller_status WHERE loop_id=? AND seq > ? ORDER BY seq",
            (loop.loop_id, seq))]


def click_and_wait(browser, button, state, timeout=30):
    """Clicks @p button; waits for the newest action's state; returns its text."""
    before = len(browser.find_elements(By.CSS_SELECTOR, "#actions li"))
    browser.find_element(By.ID, button).click()
    def settled(d):
        items = d.find_elements(By.CSS_SELECTOR, "#actions li")
        if len(items) <= before or items[0].get_attribute("data-state") in ("sent", "delivered"):
            return None
        return items[0]
    item = WebDriverWait(browser, timeout).until(settled)
    assert item.get_attribute("data-state") == state, item.text
    return item.text


def test_a_write_without_the_token_is_refused(browser, loop, shots):
    status, reply = loop.post("/api/command", {"command": "LEARNING_OFF"})
    assert status == 401, reply
    status, reply = loop.post("/api/command", {"command": "LEARNING_OFF"}, token="0" * 32)
    assert status == 401, reply
    open_loop_page(browser, loop)
    field = browser.find_element(By.ID, "token")
    field.clear()
    mark = last_seq(loop)
    text = click_and_wait(browser, "learning-off", "refused")
    assert "401" in text
    shots(browser, "loop_refused.png")
    loop.wait_samples(loop.status()["joined"] + 200)
    learning = statuses_after(loop, mark, "learning")
    assert len(learning) >= 200 and all(learning), "learning changed without the token"
    field.send_keys(loop.token)


def test_learning_off_from_the_page_changes_the_controller_s_status(browser, loop, shots):
    open_loop_page(browser, loop)
    mark = last_seq(loop)
    text = click_and_wait(browser, "learning-off", "acknowledged")
    assert "delivered to 1 readers" in text, text  # the controller's command reader, by DDS
    WebDriverWait(browser, 30).until(
        lambda d: d.find_element(By.ID, "learning").get_attribute("data-learning") == "off")
    learning = statuses_after(loop, mark, "learning")
    assert 0 in learning, "no status after the click shows learning off"
    assert all(v == 0 for v in learning[learning.index(0):]), "learning came back on by itself"
    shots(browser, "loop_learning_off.png")
    click_and_wait(browser, "learning-on", "acknowledged")
    assert statuses_after(loop, last_seq(loop) - 1, "learning")[-1] == 1


def test_manual_and_auto_from_the_page(browser, loop):
    open_loop_page(browser, loop)
    mark = last_seq(loop)
    click_and_wait(browser, "manual", "acknowledged")
    assert browser.find_element(By.ID, "mode").get_attribute("data-mode") == "manual"
    assert 0 in statuses_after(loop, mark, "auto_mode")
    click_and_wait(browser, "auto", "acknowledged")
    wait_for("a status in AUTO", lambda: statuses_after(loop, last_seq(loop) - 1, "auto_mode") == [1], 30)


def test_a_set_point_from_the_page_moves_the_cv(browser, loop, shots):
    open_loop_page(browser, loop)
    field = browser.find_element(By.ID, "setpoint-0")
    before = float(field.get_attribute("value"))
    target = before + 0.5
    field.clear()
    field.send_keys(str(target))
    mark = last_seq(loop)
    click_and_wait(browser, "apply-setpoint", "acknowledged")

    # The first sample the controller worked towards the new set point.
    with loop.log() as connection:
        (changed,) = connection.execute(
            "SELECT min(seq) FROM controller_status WHERE loop_id=? AND seq > ? AND "
            "json_extract(setpoint, '$[0]') = ?", (loop.loop_id, mark, target)).fetchone()
    assert changed is not None, "no status after the click has the new set point"
    # The CV follows: over the cycle (300 samples) after a settling of 100, x_D averages at
    # the new set point. (Single samples swing by up to 0.2 at each of the pattern's feed
    # steps, which the network is still learning to answer.)
    wait_for("a cycle of samples after the set point", lambda: last_seq(loop) > changed + 400, 120, 0.5)
    with loop.log() as connection:
        x_d = [json.loads(y)[0] for (y,) in connection.execute(
            "SELECT y FROM measurement WHERE loop_id=? AND seq > ? AND seq <= ? GROUP BY seq",
            (loop.loop_id, changed + 100, changed + 400))]
    assert len(x_d) == 300
    mean = sum(x_d) / len(x_d)
    assert abs(mean - target) < 0.05, f"x_D averages {mean} after its set point went to {target}"
    setpoints = statuses_after(loop, mark, "setpoint")
    assert json.loads(setpoints[-1])[0] == target
    WebDriverWait(browser, 30).until(
        lambda d: d.execute_script("return Hmi.drawn.cv0.rows.slice(-1)[0][2]") == target)
    check_drawn_against_log(browser, loop)
    shots(browser, "loop_setpoint.png")


def test_the_page_scrolls_back_over_the_log(browser, loop, shots):
    open_loop_page(browser, loop)
    # The first live sample when "earlier" is clicked (in one script: the feed goes on).
    live_first = browser.execute_script("""
        const first = Math.min(...Hmi.state.live.keys());
        document.getElementById('earlier').click();
        return first;""")
    WebDriverWait(browser, 30).until(
        lambda d: d.find_element(By.ID, "window").text.startswith("history"))
    seqs = check_drawn_against_log(browser, loop)
    assert seqs[0] == max(0, live_first - 1500), "the history is not the page before the live one"
    assert len(seqs) == 1500
    assert seqs == list(range(seqs[0], seqs[-1] + 1)), "the history has gaps"
    shots(browser, "loop_history.png")
    browser.find_element(By.ID, "live").click()
    WebDriverWait(browser, 30).until(lambda d: d.find_element(By.ID, "window").text.startswith("live"))
