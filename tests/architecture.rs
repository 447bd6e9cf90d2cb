//! The architecture, checked: the layers run one way and no two files of `src/` import each
//! other, directly or around a loop (issue 18).
//!
//! The import graph is built from the source with `syn`, at the level of files: an edge
//! A -> B when A names an item that is defined in B. A name is followed through `use`
//! re-exports (`app/mod.rs`'s `pub use studio::Studio` sends `crate::app::Studio` on to
//! `app/studio.rs`), so a folder's `mod.rs` that gathers its children's names is a hub, not
//! a dependency of everyone who imports through it. Both `use` items and paths written in
//! place (`crate::render::theme::dark()`) count. Test-only code (`#[cfg(test)]` modules and
//! items) does not: a unit test may reach anywhere. Macro bodies are not parsed, so a path
//! written only inside `format!(..)` is not seen (none cross files today).
//!
//! The layers (README, Architecture): `sim` and `ga` know nothing above them; `experiment`
//! builds on them; `render` on those; `app` on those; `cli` and `web` sit on top. The
//! crate-wide files (`lib.rs`, `error.rs`, `platform.rs`) are below everything.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

use syn::visit::Visit;

/// A module path below the crate root, e.g. `["app", "studio"]`.
type ModPath = Vec<String>;

/// What one module (a file, or an inline `mod x { .. }` inside one) declares.
#[derive(Default)]
struct Module {
    /// The file the module's items are written in, relative to `src/`.
    file: String,
    /// Names the module defines itself (types, functions, consts, traits, macros).
    defined: BTreeSet<String>,
    /// Names brought in by `use`: name -> the absolute path it stands for.
    bound: BTreeMap<String, ModPath>,
    /// `use x::*` targets, absolute.
    globs: Vec<ModPath>,
    /// Child modules (file or inline).
    children: BTreeSet<String>,
}

/// One place where a file names something: the absolute path it names.
struct Reference {
    from: ModPath,
    path: ModPath,
}

fn src() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("src")
}

/// Whether the attributes hold a `cfg` that can be true only in a test build: the item is
/// test-only code.
fn is_test_only(attrs: &[syn::Attribute]) -> bool {
    attrs.iter().any(|a| {
        a.path().is_ident("cfg")
            && a.parse_args::<syn::Meta>()
                .is_ok_and(|m| cfg_needs_test(&m))
    })
}

/// Whether the `cfg` predicate can be true only when `test` is set: `test` itself, an
/// `all(..)` with such a part, an `any(..)` whose every part is such; never a `not(..)`
/// (`not(test)` is production code, and `not(not(test))` is written by no one).
fn cfg_needs_test(m: &syn::Meta) -> bool {
    match m {
        syn::Meta::Path(p) => p.is_ident("test"),
        syn::Meta::NameValue(_) => false,
        syn::Meta::List(l) => {
            let Ok(parts) = l.parse_args_with(
                syn::punctuated::Punctuated::<syn::Meta, syn::Token![,]>::parse_terminated,
            ) else {
                return false;
            };
            if l.path.is_ident("all") {
                parts.iter().any(cfg_needs_test)
            } else if l.path.is_ident("any") {
                !parts.is_empty() && parts.iter().all(cfg_needs_test)
            } else {
                false
            }
        }
    }
}

/// Turns a path as written in module `here` into an absolute one, or `None` for a path
/// into another crate (std, glam, egui, ...).
fn absolute(
    here: &ModPath,
    segs: &[String],
    modules: &BTreeMap<ModPath, Module>,
) -> Option<ModPath> {
    let first = segs.first()?;
    match first.as_str() {
        "crate" => Some(segs[1..].to_vec()),
        "hexevo" => Some(segs[1..].to_vec()),
        "self" => Some(
            here.iter()
                .cloned()
                .chain(segs[1..].iter().cloned())
                .collect(),
        ),
        "super" => {
            let mut base = here.clone();
            let mut rest = segs;
            while rest.first().map(String::as_str) == Some("super") {
                base.pop();
                rest = &rest[1..];
            }
            Some(base.into_iter().chain(rest.iter().cloned()).collect())
        }
        _ => {
            let m = modules.get(here)?;
            if m.children.contains(first) {
                Some(here.iter().cloned().chain(segs.iter().cloned()).collect())
            } else {
                let target = m.bound.get(first)?;
                Some(
                    target
                        .iter()
                        .cloned()
                        .chain(segs[1..].iter().cloned())
                        .collect(),
                )
            }
        }
    }
}

/// The file that defines what `path` names, following re-exports.
fn resolve(path: &[String], modules: &BTreeMap<ModPath, Module>, depth: usize) -> Option<String> {
    if depth > 16 {
        return None;
    }
    let mut m: ModPath = Vec::new();
    for (i, seg) in path.iter().enumerate() {
        let module = modules.get(&m)?;
        if module.children.contains(seg) {
            m.push(seg.clone());
            continue;
        }
        if module.defined.contains(seg) {
            return Some(module.file.clone());
        }
        if let Some(target) = module.bound.get(seg) {
            let full: ModPath = target
                .iter()
                .cloned()
                .chain(path[i + 1..].iter().cloned())
                .collect();
            return resolve(&full, modules, depth + 1).or_else(|| Some(module.file.clone()));
        }
        for g in &module.globs {
            let full: ModPath = g.iter().cloned().chain(path[i..].iter().cloned()).collect();
            if let Some(f) = resolve(&full, modules, depth + 1) {
                if modules.get(g).map(|gm| gm.file.as_str()) != Some(f.as_str()) || {
                    let gm = &modules[g];
                    gm.defined.contains(seg) || gm.bound.contains_key(seg)
                } {
                    return Some(f);
                }
            }
        }
        return Some(module.file.clone());
    }
    // The path names a module, not an item in it (`use crate::experiment::study;`): what
    // the file then names through it is followed on its own.
    None
}

/// One leaf of a `use` tree: the module it is written in, the path, the name it binds,
/// whether it is a glob, whether it is a re-export (`pub use`: a name offered, not a
/// dependency of the file's own code).
type UseLeaf = (ModPath, Vec<String>, Option<String>, bool, bool);

/// Collects, for one parsed file, its modules (the file and its inline modules) and the
/// paths it writes.
struct Collector<'a> {
    stack: Vec<ModPath>,
    file: String,
    modules: &'a mut BTreeMap<ModPath, Module>,
    /// Each `use` leaf.
    uses: Vec<UseLeaf>,
    /// Whether the `use` item being flattened is a re-export.
    public: bool,
    paths: Vec<(ModPath, Vec<String>)>,
    test_children: Vec<ModPath>,
}

impl Collector<'_> {
    fn here(&self) -> ModPath {
        self.stack.last().cloned().unwrap_or_default()
    }
    fn module(&mut self) -> &mut Module {
        let here = self.here();
        let file = self.file.clone();
        self.modules.entry(here).or_insert_with(|| Module {
            file,
            ..Module::default()
        })
    }
    fn define(&mut self, name: String) {
        self.module().defined.insert(name);
    }
    fn flatten(&mut self, prefix: Vec<String>, tree: &syn::UseTree) {
        let here = self.here();
        match tree {
            syn::UseTree::Path(p) => {
                let mut next = prefix;
                next.push(p.ident.to_string());
                self.flatten(next, &p.tree);
            }
            syn::UseTree::Name(n) => {
                let name = n.ident.to_string();
                let mut full = prefix;
                if name != "self" {
                    full.push(name.clone());
                }
                let bound = full.last().cloned();
                self.uses.push((here, full, bound, false, self.public));
            }
            syn::UseTree::Rename(r) => {
                let mut full = prefix;
                if r.ident != "self" {
                    full.push(r.ident.to_string());
                }
                self.uses
                    .push((here, full, Some(r.rename.to_string()), false, self.public));
            }
            syn::UseTree::Glob(_) => self.uses.push((here, prefix, None, true, self.public)),
            syn::UseTree::Group(g) => {
                for t in &g.items {
                    self.flatten(prefix.clone(), t);
                }
            }
        }
    }
}

fn item_attrs(item: &syn::Item) -> &[syn::Attribute] {
    match item {
        syn::Item::Const(i) => &i.attrs,
        syn::Item::Enum(i) => &i.attrs,
        syn::Item::Fn(i) => &i.attrs,
        syn::Item::Impl(i) => &i.attrs,
        syn::Item::Macro(i) => &i.attrs,
        syn::Item::Mod(i) => &i.attrs,
        syn::Item::Static(i) => &i.attrs,
        syn::Item::Struct(i) => &i.attrs,
        syn::Item::Trait(i) => &i.attrs,
        syn::Item::Type(i) => &i.attrs,
        syn::Item::Union(i) => &i.attrs,
        syn::Item::Use(i) => &i.attrs,
        _ => &[],
    }
}

impl<'ast> Visit<'ast> for Collector<'_> {
    fn visit_item(&mut self, item: &'ast syn::Item) {
        if is_test_only(item_attrs(item)) {
            if let syn::Item::Mod(m) = item {
                if m.content.is_none() {
                    let mut child = self.here();
                    child.push(m.ident.to_string());
                    self.test_children.push(child);
                }
            }
            return;
        }
        match item {
            syn::Item::Mod(m) => {
                let name = m.ident.to_string();
                self.module().children.insert(name.clone());
                if m.content.is_some() {
                    let mut child = self.here();
                    child.push(name);
                    self.stack.push(child);
                    self.module();
                    syn::visit::visit_item_mod(self, m);
                    self.stack.pop();
                }
                return;
            }
            syn::Item::Use(u) => {
                self.public = !matches!(u.vis, syn::Visibility::Inherited);
                self.flatten(Vec::new(), &u.tree);
                self.public = false;
                return;
            }
            syn::Item::Const(i) => self.define(i.ident.to_string()),
            syn::Item::Enum(i) => self.define(i.ident.to_string()),
            syn::Item::Fn(i) => self.define(i.sig.ident.to_string()),
            syn::Item::Static(i) => self.define(i.ident.to_string()),
            syn::Item::Struct(i) => self.define(i.ident.to_string()),
            syn::Item::Trait(i) => self.define(i.ident.to_string()),
            syn::Item::Type(i) => self.define(i.ident.to_string()),
            syn::Item::Union(i) => self.define(i.ident.to_string()),
            syn::Item::Macro(i) => {
                if let Some(id) = &i.ident {
                    self.define(id.to_string());
                }
            }
            _ => {}
        }
        syn::visit::visit_item(self, item);
    }

    fn visit_impl_item_fn(&mut self, f: &'ast syn::ImplItemFn) {
        if !is_test_only(&f.attrs) {
            syn::visit::visit_impl_item_fn(self, f);
        }
    }

    fn visit_stmt(&mut self, s: &'ast syn::Stmt) {
        if let syn::Stmt::Item(syn::Item::Use(u)) = s {
            self.flatten(Vec::new(), &u.tree);
            return;
        }
        syn::visit::visit_stmt(self, s);
    }

    fn visit_path(&mut self, p: &'ast syn::Path) {
        if !p.segments.is_empty() {
            let segs = p.segments.iter().map(|s| s.ident.to_string()).collect();
            self.paths.push((self.here(), segs));
        }
        syn::visit::visit_path(self, p);
    }
}

/// The files of `src/` (without `main.rs`, the binary): each path relative to `src/`, and
/// its text.
fn source_files() -> Vec<(String, String)> {
    let root = src();
    let mut files = Vec::new();
    let mut todo = vec![root.clone()];
    while let Some(dir) = todo.pop() {
        for entry in std::fs::read_dir(&dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                todo.push(path);
                continue;
            }
            if path.extension().and_then(|e| e.to_str()) != Some("rs") {
                continue;
            }
            let rel = path
                .strip_prefix(&root)
                .unwrap()
                .to_string_lossy()
                .replace('\\', "/");
            if rel == "main.rs" {
                continue;
            }
            let text = std::fs::read_to_string(&path).unwrap();
            files.push((rel, text));
        }
    }
    files
}

/// The file-level import graph of `src/`: file -> the files it names, each with one path
/// that names it (the evidence printed on failure).
fn import_graph() -> BTreeMap<String, BTreeMap<String, String>> {
    graph_of(&source_files())
}

/// The file-level import graph of the files `(path relative to src/, text)`.
fn graph_of(sources: &[(String, String)]) -> BTreeMap<String, BTreeMap<String, String>> {
    let mut files: Vec<(ModPath, String, &str)> = Vec::new();
    for (rel, text) in sources {
        let stem = rel.trim_end_matches(".rs");
        let mut m: ModPath = stem.split('/').map(str::to_string).collect();
        if m.last().map(String::as_str) == Some("mod") || rel == "lib.rs" {
            m.pop();
        }
        files.push((m, rel.clone(), text));
    }
    files.sort();

    let mut modules: BTreeMap<ModPath, Module> = BTreeMap::new();
    let mut uses = Vec::new();
    let mut paths = Vec::new();
    let mut test_only: BTreeSet<ModPath> = BTreeSet::new();
    for (m, rel, text) in &files {
        let ast = syn::parse_file(text).unwrap_or_else(|e| panic!("src/{rel}: {e}"));
        let mut c = Collector {
            stack: vec![m.clone()],
            file: rel.clone(),
            modules: &mut modules,
            uses: Vec::new(),
            paths: Vec::new(),
            test_children: Vec::new(),
            public: false,
        };
        c.module();
        c.visit_file(&ast);
        uses.extend(c.uses);
        paths.extend(c.paths);
        test_only.extend(c.test_children);
    }
    let is_test = |m: &ModPath| test_only.iter().any(|t| m.starts_with(t));
    // Bind every `use` (two passes: a binding may go through another module's binding).
    for _ in 0..2 {
        for (here, full, bound, glob, _) in &uses {
            let Some(abs) = absolute(here, full, &modules) else {
                continue;
            };
            let module = modules.get_mut(here).unwrap();
            if *glob {
                if !module.globs.contains(&abs) {
                    module.globs.push(abs);
                }
            } else if let Some(name) = bound {
                module.bound.insert(name.clone(), abs);
            }
        }
    }
    let mut refs: Vec<Reference> = Vec::new();
    for (here, full, _, glob, public) in &uses {
        if *glob {
            continue;
        }
        if let Some(abs) = absolute(here, full, &modules) {
            // A module re-exporting its own children's names is their hub, not their user;
            // any other `pub use` depends on what it re-exports.
            if *public && abs.len() > here.len() && abs.starts_with(here) {
                continue;
            }
            refs.push(Reference {
                from: here.clone(),
                path: abs,
            });
        }
    }
    for (here, segs) in &paths {
        if let Some(abs) = absolute(here, segs, &modules) {
            refs.push(Reference {
                from: here.clone(),
                path: abs,
            });
        }
    }

    let mut graph: BTreeMap<String, BTreeMap<String, String>> = BTreeMap::new();
    for (m, rel, _) in &files {
        if !is_test(m) {
            graph.entry(rel.clone()).or_default();
        }
    }
    for r in refs {
        if is_test(&r.from) {
            continue;
        }
        let from = modules[&r.from].file.clone();
        let Some(to) = resolve(&r.path, &modules, 0) else {
            continue;
        };
        let to_module = modules
            .iter()
            .find(|(_, m)| m.file == to)
            .map(|(p, _)| p.clone());
        if to == from || to_module.as_ref().is_some_and(&is_test) {
            continue;
        }
        graph
            .entry(from)
            .or_default()
            .entry(to)
            .or_insert_with(|| format!("crate::{}", r.path.join("::")));
    }
    graph
}

/// Strongly connected components of more than one file (Tarjan).
fn cycles(graph: &BTreeMap<String, BTreeMap<String, String>>) -> Vec<Vec<String>> {
    struct State<'g> {
        graph: &'g BTreeMap<String, BTreeMap<String, String>>,
        index: BTreeMap<&'g str, usize>,
        low: BTreeMap<&'g str, usize>,
        stack: Vec<&'g str>,
        on: BTreeSet<&'g str>,
        next: usize,
        out: Vec<Vec<String>>,
    }
    fn visit<'g>(s: &mut State<'g>, v: &'g str) {
        s.index.insert(v, s.next);
        s.low.insert(v, s.next);
        s.next += 1;
        s.stack.push(v);
        s.on.insert(v);
        let graph = s.graph;
        for w in graph.get(v).into_iter().flat_map(|e| e.keys()) {
            let w = w.as_str();
            if !s.index.contains_key(w) {
                visit(s, w);
                let lw = s.low[w];
                let lv = s.low.get_mut(v).unwrap();
                *lv = (*lv).min(lw);
            } else if s.on.contains(w) {
                let iw = s.index[w];
                let lv = s.low.get_mut(v).unwrap();
                *lv = (*lv).min(iw);
            }
        }
        if s.low[v] == s.index[v] {
            let mut comp = Vec::new();
            loop {
                let w = s.stack.pop().unwrap();
                s.on.remove(w);
                comp.push(w.to_string());
                if w == v {
                    break;
                }
            }
            if comp.len() > 1 {
                comp.sort();
                s.out.push(comp);
            }
        }
    }
    let mut s = State {
        graph,
        index: BTreeMap::new(),
        low: BTreeMap::new(),
        stack: Vec::new(),
        on: BTreeSet::new(),
        next: 0,
        out: Vec::new(),
    };
    for v in graph.keys() {
        if !s.index.contains_key(v.as_str()) {
            visit(&mut s, v);
        }
    }
    s.out
}

/// The layer a file of `src/` belongs to; a file may import only from its own layer or below.
fn layer(file: &str) -> (usize, &'static str) {
    let top = file.split('/').next().unwrap().trim_end_matches(".rs");
    match top {
        "lib" | "error" | "platform" => (0, "the crate root"),
        "sim" => (1, "sim"),
        "ga" => (2, "ga"),
        "experiment" => (3, "experiment"),
        "render" => (4, "render"),
        "app" => (5, "app"),
        "cli" | "web" => (6, "cli/web"),
        other => {
            panic!("src/{file}: no layer for the folder {other:?}; add it to tests/architecture.rs")
        }
    }
}

/// Each edge of `graph` from a file to a higher layer's, in words.
fn upward_edges(graph: &BTreeMap<String, BTreeMap<String, String>>) -> Vec<String> {
    let mut wrong = Vec::new();
    for (from, edges) in graph {
        let (lf, nf) = layer(from);
        if lf == 0 {
            continue;
        }
        for (to, path) in edges {
            let (lt, nt) = layer(to);
            if lt > lf {
                wrong.push(format!(
                    "src/{from} ({nf}) imports src/{to} ({nt}) via {path}"
                ));
            }
        }
    }
    wrong
}

#[test]
fn the_layers_run_one_way() {
    let wrong = upward_edges(&import_graph());
    assert!(
        wrong.is_empty(),
        "a lower layer imports a higher one:\n{}",
        wrong.join("\n")
    );
}

#[test]
fn no_two_files_import_each_other_directly_or_around_a_loop() {
    let graph = import_graph();
    let found = cycles(&graph);
    let mut report = Vec::new();
    for comp in &found {
        report.push(format!("cycle among {} files:", comp.len()));
        for from in comp {
            for (to, path) in &graph[from] {
                if comp.contains(to) {
                    report.push(format!("  src/{from} -> src/{to} (via {path})"));
                }
            }
        }
    }
    assert!(found.is_empty(), "{}", report.join("\n"));
}

/// The checker itself: it sees an edge that is there, through a re-export, and a cycle it is shown.
#[test]
fn the_import_graph_sees_re_exports_and_cycles() {
    let graph = import_graph();
    // `app/desktop.rs` names `Studio` through `app/mod.rs`'s re-export: the edge goes to the
    // file that defines it.
    assert!(
        graph["app/desktop.rs"].contains_key("app/studio.rs"),
        "{:?}",
        graph["app/desktop.rs"]
    );
    // A file of a lower layer that imports a higher one is flagged, and only it.
    let mut upward: BTreeMap<String, BTreeMap<String, String>> = BTreeMap::new();
    for (a, b) in [
        ("sim/world.rs", "app/studio.rs"),
        ("app/studio.rs", "sim/world.rs"),
        ("app/studio.rs", "app/mod.rs"),
        ("lib.rs", "app/mod.rs"),
    ] {
        upward
            .entry(a.into())
            .or_default()
            .insert(b.into(), format!("crate::{b}"));
    }
    assert_eq!(
        upward_edges(&upward),
        vec!["src/sim/world.rs (sim) imports src/app/studio.rs (app) via crate::app/studio.rs"]
    );
    let mut toy: BTreeMap<String, BTreeMap<String, String>> = BTreeMap::new();
    for (a, b) in [("a", "b"), ("b", "c"), ("c", "a"), ("c", "d")] {
        toy.entry(a.into())
            .or_default()
            .insert(b.into(), String::new());
        toy.entry(b.into()).or_default();
    }
    toy.entry("d".into()).or_default();
    assert_eq!(
        cycles(&toy),
        vec![vec!["a".to_string(), "b".into(), "c".into()]]
    );
}

/// The checker reads a made-up `src/`: a lower layer's `pub use` of a higher one is an edge,
/// a hub's `pub use` of its own children is not; code under a `cfg` that needs `test` is
/// left out, code under any other `cfg` is seen.
#[test]
fn the_import_graph_sees_re_exports_upward_and_reads_cfg_predicates() {
    let files = [
        ("lib.rs", "pub mod render;\npub mod sim;\n"),
        ("render/mod.rs", "mod theme;\npub use theme::Theme;\n"),
        ("render/theme.rs", "pub struct Theme;\npub struct Dark;\n"),
        (
            "sim/mod.rs",
            "mod c;\nmod lab;\nmod world;\npub use world::World;\npub use crate::render::Theme;\n",
        ),
        (
            "sim/world.rs",
            concat!(
                "pub struct World;\n",
                "#[cfg(all(test, not(feature = \"x\")))]\n",
                "fn a() { let _ = crate::render::Theme; }\n",
                "#[cfg(any(test, feature = \"x\"))]\n",
                "fn b() { let _ = crate::render::theme::Dark; }\n",
            ),
        ),
        (
            "sim/c.rs",
            "#[cfg(not(test))]\nfn c() { let _ = crate::render::Theme; }\n",
        ),
        (
            "sim/lab.rs",
            "#[cfg(test)]\nfn d() { let _ = crate::render::Theme; }\n",
        ),
    ];
    let sources: Vec<(String, String)> = files
        .iter()
        .map(|(f, t)| (f.to_string(), t.to_string()))
        .collect();
    let graph = graph_of(&sources);
    let edges = |f: &str| graph[f].keys().cloned().collect::<Vec<_>>();
    assert_eq!(edges("sim/mod.rs"), ["render/theme.rs"]);
    assert!(edges("render/mod.rs").is_empty());
    assert_eq!(edges("sim/world.rs"), ["render/theme.rs"]);
    assert!(graph["sim/world.rs"]["render/theme.rs"].ends_with("Dark"));
    assert_eq!(edges("sim/c.rs"), ["render/theme.rs"]);
    assert!(edges("sim/lab.rs").is_empty());
    assert_eq!(upward_edges(&graph).len(), 3, "{:?}", upward_edges(&graph));
}

/// Where the desktop and the page may differ in code: the platform seams (`platform.rs` for
/// the layers below the app, `app/platform/` for the app's threads, downloads and clocks),
/// the entry points that pick which modules exist (`lib.rs`, `app/mod.rs`; `main.rs` is not
/// scanned), and the batch evaluator's SIMD dispatch, which asks for wasm32's `simd128`
/// beside x86_64 and aarch64 (a choice of instructions, not of desktop or page).
fn may_say_wasm32(file: &str) -> bool {
    matches!(
        file,
        "platform.rs" | "lib.rs" | "app/mod.rs" | "sim/batch/dispatch.rs"
    ) || file.starts_with("app/platform/")
}

/// The lines outside those files that name the wasm32 target in code (comments do not
/// count): `file:line: text`.
fn stray_wasm32_sites(sources: &[(String, String)]) -> Vec<String> {
    let mut found = Vec::new();
    for (file, text) in sources {
        if may_say_wasm32(file) {
            continue;
        }
        for (i, line) in text.lines().enumerate() {
            let code = line.trim_start();
            if !code.starts_with("//") && code.contains("target_arch = \"wasm32\"") {
                found.push(format!("src/{file}:{}: {}", i + 1, code));
            }
        }
    }
    found
}

#[test]
fn only_the_platform_seams_tell_the_desktop_from_the_page() {
    let stray = stray_wasm32_sites(&source_files());
    assert!(
        stray.is_empty(),
        "cfg(target_arch = \"wasm32\") outside the platform seams (put the difference in \
         src/platform.rs or src/app/platform/ and call it from here):\n{}",
        stray.join("\n")
    );
}

/// The checker itself: a site in a panel is found, one in a seam or a comment is not.
#[test]
fn the_wasm32_scan_finds_a_stray_site() {
    let file = |name: &str, text: &str| (name.to_string(), text.to_string());
    let sources = [
        file("app/panels/x.rs", "// cfg(target_arch = \"wasm32\") in a comment\n#[cfg(target_arch = \"wasm32\")]\nfn f() {}\n"),
        file("app/platform/page.rs", "#[cfg(target_arch = \"wasm32\")]\n"),
        file("platform.rs", "#[cfg(not(target_arch = \"wasm32\"))]\n"),
    ];
    assert_eq!(
        stray_wasm32_sites(&sources),
        ["src/app/panels/x.rs:2: #[cfg(target_arch = \"wasm32\")]"]
    );
    // The real tree has sites, so the scan reads the files it should.
    assert!(source_files()
        .iter()
        .any(|(f, t)| f == "platform.rs" && t.contains("target_arch = \"wasm32\"")));
}
