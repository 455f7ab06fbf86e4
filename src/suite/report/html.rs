//! The review page: one self-contained HTML file. Failing cases first, each with a viewer
//! (actual over expected, split by a line the slider moves, or either one whole, the
//! buttons and labels saying which), zoom 1x-8x by nearest neighbour (small images start
//! at 320 px or more), the failure images side by side, ignore regions hatched; passing
//! cases collapsed, each with its reference as a thumbnail. Every image is inlined once
//! (a data URI in one JSON block); the views name it and the script sets their sources.

use super::{escape, About};
use crate::suite::{CaseResult, Outcome, Picture, Summary};
use base64::Engine as _;
use std::fmt::Write as _;

/// The smallest width a case is first shown at, in CSS pixels.
const MIN_SHOWN: u32 = 320;
/// The largest zoom.
const MAX_ZOOM: u32 = 8;

const STYLE: &str = "body{font:14px system-ui,sans-serif;margin:1.5em;color:#222}\
h1{font-size:1.3em}h2{font-size:1.1em;margin:.2em 0 .4em}\
.FAIL,.ERROR{color:#b00}.PASS{color:#070}.BLESSED{color:#05a}\
section{border:1px solid #ccc;border-radius:6px;padding:.6em 1em;margin:1em 0}\
.msg{white-space:pre-wrap;overflow-wrap:break-word;word-break:normal;font-family:ui-monospace,monospace;font-size:.9em;background:#f6f6f6;padding:.4em .6em;border-radius:4px}\
code{overflow-wrap:break-word;word-break:normal}.w{white-space:nowrap}\
.tools{display:flex;gap:1.2em;flex-wrap:wrap;align-items:center;margin:.5em 0}\
.tools button{font:inherit;padding:.1em .55em;border:1px solid #999;background:#fff;border-radius:3px;cursor:pointer}\
.tools button[aria-pressed=true]{background:#234;color:#fff;border-color:#234}\
.showing{font-weight:600}\
.scroll{overflow:auto;max-width:100%;padding-bottom:2px}\
.img{display:block;width:calc(var(--w)*var(--z)*1px);max-width:none;height:auto;image-rendering:pixelated;background:repeating-conic-gradient(#e4e4e4 0 25%,#fff 0 50%) 0 0/16px 16px}\
.stage,.frame{position:relative;display:inline-block;line-height:0;border:1px solid #bbb}\
.stage{cursor:col-resize}\
.stage .over{position:absolute;left:0;top:0;clip-path:inset(0 calc(100% - var(--s)) 0 0)}\
.stage .line{position:absolute;top:0;bottom:0;left:var(--s);width:2px;margin-left:-1px;background:#ff00c8;box-shadow:0 0 0 1px rgba(255,255,255,.8)}\
.stage[data-mode=expected] .over,.stage[data-mode=expected] .line,.stage[data-mode=actual] .line{display:none}\
.stage[data-mode=actual] .over{clip-path:none}\
.tag{position:absolute;top:4px;font:600 12px system-ui,sans-serif;line-height:1.4;padding:0 5px;background:rgba(20,30,40,.8);color:#fff;border-radius:3px;pointer-events:none}\
.tag.tl{left:4px}.tag.tr{right:4px}.tag:empty{display:none}\
.ign{position:absolute;pointer-events:none;outline:1px dashed #c0c;background:repeating-linear-gradient(45deg,rgba(204,0,204,.45) 0 3px,transparent 3px 8px)}\
.row .img{width:calc(var(--w)*var(--z0)*1px)}\
.slider{width:min(100%,calc(var(--w)*var(--z)*1px));display:block;margin:.4em 0}\
.row{display:flex;gap:1em;flex-wrap:wrap;align-items:flex-start;margin-top:.6em}\
figure{margin:0}figcaption{font-size:.85em;color:#555;margin-top:.2em;max-width:40em}\
details{margin:.3em 0}details>div{margin:.4em 0 .6em 1.2em}\
.thumb{width:320px;height:auto;display:block;border:1px solid #bbb;background:repeating-conic-gradient(#e4e4e4 0 25%,#fff 0 50%) 0 0/16px 16px}\
.thumb.up{image-rendering:pixelated}";

/// Sets the images' sources from the one JSON block, and wires zoom, mode and the slider.
const SCRIPT: &str = r#"(function(){
var data=JSON.parse(document.getElementById('vk-images').textContent);
document.querySelectorAll('img[data-img]').forEach(function(i){i.src=data[i.dataset.img];});
var words={split:['actual','expected','showing actual left of the line, expected right'],
expected:['expected','','showing expected'],actual:['actual','','showing actual']};
document.querySelectorAll('section.case').forEach(function(sec){
  function press(sel,on){sec.querySelectorAll(sel).forEach(function(b){b.setAttribute('aria-pressed',String(on(b)));});}
  function zoom(z){sec.style.setProperty('--z',z);press('button[data-z]',function(b){return +b.dataset.z===z;});}
  sec.querySelectorAll('button[data-z]').forEach(function(b){b.addEventListener('click',function(){zoom(+b.dataset.z);});});
  var stage=sec.querySelector('.stage');
  if(!stage){return;}
  var slider=sec.querySelector('.slider'),showing=sec.querySelector('.showing');
  var tl=stage.querySelector('.tl'),tr=stage.querySelector('.tr');
  function mode(m){stage.dataset.mode=m;tl.textContent=words[m][0];tr.textContent=words[m][1];
    showing.textContent=words[m][2];press('button[data-m]',function(b){return b.dataset.m===m;});}
  function split(p){p=Math.max(0,Math.min(100,p));slider.value=p;stage.style.setProperty('--s',p+'%');if(stage.dataset.mode!=='split'){mode('split');}}
  sec.querySelectorAll('button[data-m]').forEach(function(b){b.addEventListener('click',function(){mode(b.dataset.m);});});
  slider.addEventListener('input',function(){split(+slider.value);});
  stage.addEventListener('click',function(e){var r=stage.getBoundingClientRect();split(100*(e.clientX-r.left)/r.width);});
});
})();"#;

/// Longest word kept on one line: longer ones may break where the browser can.
const MAX_UNBROKEN: usize = 60;

/// `text` escaped, each word (a run without spaces) that has a character a browser may
/// break after (`-`, `/`, ...) and is at most [`MAX_UNBROKEN`] long kept on one line, so a
/// message wraps at its spaces: `--bless` never becomes `--` and `bless`.
pub(crate) fn words(text: &str) -> String {
    let mut out = String::with_capacity(text.len() + text.len() / 4);
    for (i, word) in text.split(' ').enumerate() {
        if i > 0 {
            out.push(' ');
        }
        let breakable = word.chars().any(|c| !c.is_alphanumeric());
        if breakable && word.chars().count() <= MAX_UNBROKEN {
            let _ = write!(out, "<span class=\"w\">{}</span>", escape(word));
        } else {
            out.push_str(&escape(word));
        }
    }
    out
}

/// The first zoom of an image `width` wide: the smallest that shows it at least
/// [`MIN_SHOWN`] px wide, 1 to [`MAX_ZOOM`].
pub(crate) fn first_zoom(width: u32) -> u32 {
    MIN_SHOWN.div_ceil(width.max(1)).clamp(1, MAX_ZOOM)
}

/// The page's images: each inlined once, named `iN`.
#[derive(Default)]
struct Images(Vec<String>);

impl Images {
    fn add(&mut self, pic: &Picture) -> String {
        let uri = format!(
            "data:image/png;base64,{}",
            base64::engine::general_purpose::STANDARD.encode(&pic.png)
        );
        self.0.push(uri);
        format!("i{}", self.0.len() - 1)
    }

    fn block(&self) -> String {
        let map: serde_json::Map<String, serde_json::Value> = self
            .0
            .iter()
            .enumerate()
            .map(|(i, u)| (format!("i{i}"), serde_json::Value::String(u.clone())))
            .collect();
        serde_json::to_string(&map).expect("JSON of strings")
    }
}

/// The hatched overlays of a case's ignore regions, placed in percent of an image of `size`.
fn ignore_overlays(r: &CaseResult, size: (u32, u32)) -> String {
    let mut h = String::new();
    let pct = |v: u32, of: u32| 100.0 * f64::from(v) / f64::from(of.max(1));
    for g in &r.case.settings.ignore {
        let _ = write!(
            h,
            "<div class=\"ign\" title=\"ignored: [{}, {}, {}, {}]\" style=\"left:{:.4}%;top:{:.4}%;width:{:.4}%;height:{:.4}%\"></div>",
            g.x,
            g.y,
            g.width,
            g.height,
            pct(g.x, size.0),
            pct(g.y, size.1),
            pct(g.width, size.0),
            pct(g.height, size.1)
        );
    }
    h
}

fn img(id: &str, alt: &str, pic: &Picture, class: &str) -> String {
    format!(
        "<img class=\"{class}\" data-img=\"{id}\" alt=\"{}\" width=\"{}\" height=\"{}\" style=\"--w:{}\">",
        escape(alt),
        pic.size.0,
        pic.size.1,
        pic.size.0
    )
}

/// One HTML page of the run (see the module docs).
pub fn html(about: &About, results: &[CaseResult]) -> String {
    let s = Summary::of(results);
    let mut images = Images::default();
    let mut body = String::new();
    let failing = |r: &&CaseResult| matches!(r.outcome, Outcome::Fail(_) | Outcome::Error(_));
    for (n, r) in results.iter().filter(failing).enumerate() {
        section(&mut body, &mut images, n, r);
    }
    let passing: Vec<&CaseResult> = results.iter().filter(|r| !failing(r)).collect();
    if !passing.is_empty() {
        let _ = writeln!(body, "<h2>{} passing</h2>", passing.len());
        for r in passing {
            let _ = write!(
                body,
                "<details><summary><span class=\"{v}\">{v}</span> {}</summary><div><p class=\"msg\">{}</p>",
                escape(&r.case.name),
                words(&r.line()),
                v = r.verdict()
            );
            if let Some(pic) = &r.pictures.reference {
                let id = images.add(pic);
                let class = if pic.size.0 < MIN_SHOWN {
                    "thumb up"
                } else {
                    "thumb"
                };
                let _ = write!(
                    body,
                    "<figure>{}<figcaption>reference (the render matched it): <code>{}</code></figcaption></figure>",
                    img(&id, &format!("reference of {}", r.case.name), pic, class),
                    words(&pic.path.display().to_string())
                );
            }
            body.push_str("</div></details>\n");
        }
    }
    let mut h = String::new();
    let shard = about
        .shard
        .map(|s| format!(", shard {s}"))
        .unwrap_or_default();
    let _ = write!(
        h,
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><link rel=\"icon\" href=\"data:,\">\
         <meta name=\"viewport\" content=\"width=device-width\">\
         <title>vkcurves test {suite}</title><style>{STYLE}</style></head><body>\n\
         <h1>vkcurves test {suite}</h1>\n<p class=\"{verdict}\">{summary}</p>\n\
         <p>driver {driver}{shard}; failing cases first: drag the slider (or click the image) to move \
         the line between actual (left) and expected (right); zoom is nearest neighbour.</p>\n{body}\
         <script type=\"application/json\" id=\"vk-images\">{images}</script>\n<script>{SCRIPT}</script>\n\
         </body></html>\n",
        suite = escape(&about.suite),
        verdict = if s.success() { "PASS" } else { "FAIL" },
        summary = escape(&s.to_string()),
        driver = escape(&about.driver),
        images = images.block(),
    );
    h
}

/// A failing case's section.
fn section(h: &mut String, images: &mut Images, n: usize, r: &CaseResult) {
    let p = &r.pictures;
    let width = [&p.actual, &p.expected, &p.diff]
        .into_iter()
        .flatten()
        .map(|pic| pic.size.0)
        .max()
        .unwrap_or(MIN_SHOWN);
    let zoom = first_zoom(width);
    let reference = r.reference.as_ref().map_or_else(
        || r.case.reference.display().to_string(),
        |u| {
            let mut t = u.path.display().to_string();
            if u.per_driver {
                t += " (this driver's)";
            }
            t
        },
    );
    let _ = write!(
        h,
        "<section class=\"case\" id=\"case-{n}\" data-z=\"{zoom}\" style=\"--z:{zoom};--z0:{zoom}\">\
         <h2><span class=\"{v}\">{v}</span> {name}</h2>\n<p class=\"msg\">{msg}</p>\n\
         <p>scene <code>{scene}</code>, reference <code>{reference}</code></p>\n",
        v = r.verdict(),
        name = escape(&r.case.name),
        msg = words(r.message().unwrap_or("")),
        scene = words(&r.case.scene_file.display().to_string()),
        reference = words(&reference),
    );
    let ids: Vec<(&str, &Picture, String)> = p
        .written()
        .map(|(kind, pic)| (kind, pic, images.add(pic)))
        .collect();
    if ids.is_empty() {
        h.push_str("</section>\n");
        return;
    }
    let id_of = |kind: &str| ids.iter().find(|(k, ..)| *k == kind);
    let viewer = match (id_of("expected"), id_of("actual")) {
        (Some(e), Some(a)) if e.1.size == a.1.size => Some((e, a)),
        _ => None,
    };
    h.push_str("<div class=\"tools\"><span role=\"group\" aria-label=\"zoom\">zoom ");
    for z in [1, 2, 4, 8] {
        let _ = write!(
            h,
            "<button data-z=\"{z}\" aria-pressed=\"{}\">{z}\u{d7}</button> ",
            z == zoom
        );
    }
    h.push_str("</span>");
    if viewer.is_some() {
        h.push_str(
            "<span role=\"group\" aria-label=\"show\">show \
             <button data-m=\"split\" aria-pressed=\"true\">split</button> \
             <button data-m=\"expected\" aria-pressed=\"false\">expected</button> \
             <button data-m=\"actual\" aria-pressed=\"false\">actual</button></span>\
             <span class=\"showing\">showing actual left of the line, expected right</span>",
        );
    }
    h.push_str("</div>\n");
    if let Some(((_, e, eid), (_, a, aid))) = viewer {
        let _ = write!(
            h,
            "<div class=\"scroll\"><div class=\"stage\" data-mode=\"split\" style=\"--s:50%\">{}{}\
             <div class=\"line\"></div>{}<span class=\"tag tl\">actual</span><span class=\"tag tr\">expected</span></div></div>\n\
             <input class=\"slider\" type=\"range\" min=\"0\" max=\"100\" value=\"50\" style=\"--w:{}\" \
             aria-label=\"split: actual left of the line, expected right\">\n",
            img(eid, "expected", e, "img under"),
            img(aid, "actual", a, "img over"),
            ignore_overlays(r, a.size),
            a.size.0
        );
    }
    h.push_str("<div class=\"row\">");
    for (kind, pic, id) in &ids {
        let _ = write!(
            h,
            "<figure><div class=\"scroll\"><div class=\"frame\">{}{}</div></div><figcaption>{kind}: <code>{}</code></figcaption></figure>",
            // (Shown at the first zoom: the viewer above zooms.)
            img(id, kind, pic, "img"),
            // (The diff image has the regions hatched in its pixels.)
            if *kind == "diff" {
                String::new()
            } else {
                ignore_overlays(r, pic.size)
            },
            words(&pic.path.display().to_string())
        );
    }
    h.push_str("</div>\n</section>\n");
}
