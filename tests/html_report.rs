//! `report/index.html` (issue 30): one self-contained page per run set. The
//! browser check (tools/html_check, headless Chromium) runs in .ci/run after
//! the suite; here, what can be read without a browser.

mod common;

#[test]
fn the_page_is_self_contained_and_lists_every_run() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("out");
    let o = common::bin().args(["evaluate", "--quiet", "--out"]).arg(&out).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let page = std::fs::read_to_string(out.join("report/index.html")).unwrap();
    // Nothing from a network: no external script, style, image or font.
    for bad in ["src=\"http", "href=\"http", "url(http", "<link", "@import", "src=\"//"] {
        assert!(!page.contains(bad), "the page loads '{bad}'");
    }
    // 3 tasks x 10 grasps, each a row with its replay; the three figures per task inline.
    assert_eq!(page.matches("<tr data-run=\"").count(), 30);
    assert_eq!(page.matches("onclick=\"pick(").count(), 30);
    for t in ["task1", "task2", "task3"] {
        assert!(page.contains(&format!("<section id=\"task-{t}\">")), "{t}");
        assert!(page.contains(&format!("<figcaption>{t}_metrics</figcaption>")), "{t}");
    }
    assert!(page.matches("<svg").count() >= 9);
    // The data block parses, and its replays hold the arm's joints per frame.
    let start = page.find("<script id=data type=application/json>").unwrap() + 38;
    let end = start + page[start..].find("</script>").unwrap();
    let data: serde_json::Value = serde_json::from_str(&page[start..end].replace("<\\/", "</")).unwrap();
    let runs = data["runs"].as_array().unwrap();
    assert_eq!(runs.len(), 30);
    let r = &runs[5]["data"];
    let frames = r["t"].as_array().unwrap().len();
    assert!((100..=postgrasp::export::html::MAX_FRAMES).contains(&frames), "{frames} frames");
    // Per frame the arm's 7 joint positions, the object's pose and 7 torques;
    // no recording (evaluate simulates nothing).
    for (key, width) in [("q", 7), ("object", 7), ("tau", 7)] {
        let rows = r[key].as_array().unwrap();
        assert_eq!(rows.len(), frames, "{key}");
        assert!(rows.iter().all(|x| x.as_array().unwrap().len() == width), "{key}");
    }
    assert!(runs[5]["recording"].is_null());
    // The robot: every Baxter link, its primitive visuals (as many as the URDF's).
    let robot = &data["scene"]["robot"];
    let urdf = std::fs::read_to_string("urdf/baxter.urdf").unwrap();
    assert_eq!(robot["links"].as_array().unwrap().len(), urdf.matches("<link ").count());
    assert_eq!(robot["shapes"].as_array().unwrap().len(), urdf.matches("<visual").count());
    // The same inputs give the same page.
    let out2 = tmp.path().join("out2");
    assert!(common::bin().args(["evaluate", "--quiet", "--out"]).arg(&out2).output().unwrap().status.success());
    assert!(std::fs::read(out2.join("report/index.html")).unwrap() == page.as_bytes());
}

/// `pareto`'s page: self-contained, every candidate of a small set embedded with
/// the front, the knee and the objectives the menus offer.
#[test]
fn the_pareto_page_embeds_the_front() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("out");
    let o =
        common::bin().args(["pareto", "--quiet", "--task", "tasks/task2.toml", "--out"]).arg(&out).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let page = std::fs::read_to_string(out.join("report/index.html")).unwrap();
    for bad in ["src=\"http", "href=\"http", "<link", "@import"] {
        assert!(!page.contains(bad), "the page loads '{bad}'");
    }
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("report/pareto_task2.json")).unwrap()).unwrap();
    let start = page.find("<script id=data type=application/json>").unwrap() + 38;
    let end = start + page[start..].find("</script>").unwrap();
    let data: serde_json::Value = serde_json::from_str(&page[start..end].replace("<\\/", "</")).unwrap();
    assert_eq!(data["front"], report["front"]);
    assert_eq!(data["knee"], report["knee"]);
    assert_eq!(data["points"].as_array().unwrap().len(), report["candidates"].as_array().unwrap().len());
    assert_eq!(data["objectives"], serde_json::json!(["tov", "tme", "tem"]));
}

/// `robust`'s page: self-contained, a row per grasp and task, the claims, the figures inline.
#[test]
fn the_robust_page_lists_every_grasp_and_claim() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("out");
    let o = common::bin()
        .args(["robust", "--quiet", "--samples", "4", "--vary", "object.position=0.02"])
        .args(["--claims", "tasks/paper_claims.toml", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let page = std::fs::read_to_string(out.join("report/index.html")).unwrap();
    for bad in ["src=\"http", "href=\"http", "<link", "@import"] {
        assert!(!page.contains(bad), "the page loads '{bad}'");
    }
    assert_eq!(page.matches("<tr data-grasp=\"").count(), 30);
    let claims = std::fs::read_to_string("tasks/paper_claims.toml").unwrap().matches("[[claims]]").count();
    assert_eq!(page.matches("<tr data-claim=\"").count(), claims);
    assert_eq!(page.matches("<svg").count(), 6);
}
