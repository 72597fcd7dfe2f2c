//! System descriptions: several FMUs, their connections, the experiment and the recording,
//! read from JSON (format and JSON Schema: `docs/system-format.md`).
//!
//! [`SystemFile`] is the file as serde reads it; [`SystemFile::parse`] rejects unknown
//! fields, wrong types and out-of-range values with the JSON path of the offending value
//! (`$.connections[2].to`), before any FMU is touched. [`System::load`] then reads each
//! FMU's model description (unzipping only: no library is loaded, no instance made) and
//! checks every name, causality and type against it, and the graph of direct feedthrough
//! for algebraic loops. A [`System`] is built once and run any number of times
//! ([`System::run`]), each run with its own FMU instances and optional overrides.
//!
//! Why serde plus explicit checks rather than a JSON Schema crate: `jsonschema` brings
//! in a regex engine, an HTTP stack for remote `$ref`s and a few dozen crates (minutes of
//! build on the 2-core machine) for a schema of a dozen objects, and its errors still
//! could not say "no variable named x_q in QuarterCarBody". The schema in the docs is the
//! specification; `tests/system.rs` checks it against the same files with Python's
//! `jsonschema` so that the two cannot drift apart.

use std::collections::{BTreeMap, HashMap};
use std::path::{Path, PathBuf};

use crate::model::{Causality, FmiVersion, Kind, ModelInfo, Type};
use crate::{Error, Fmu};

mod file;

use file::invalid;
pub use file::*;

/// One end of a connection, resolved: component index and variable index in its FMU.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Port {
    pub component: usize,
    pub variable: usize,
}

/// A connection resolved against the model descriptions.
#[derive(Debug, Clone)]
pub struct Link {
    pub from: Vec<Port>,
    pub to: Port,
    pub kind: Kind,
    pub factor: f64,
    pub offset: f64,
}

/// A validated system with its FMUs opened (model descriptions read), ready to run.
pub struct System {
    pub file: SystemFile,
    /// Directory of the JSON file (relative paths start there).
    pub base: PathBuf,
    /// One per component (components with the same FMU share it).
    pub fmus: Vec<std::sync::Arc<Fmu>>,
    /// The `.fmu` file of each component, as resolved.
    fmu_paths: Vec<PathBuf>,
    pub links: Vec<Link>,
    /// Gauss-Seidel stepping order (component indices).
    pub order: Vec<usize>,
    /// Links whose input lies on a cycle of direct feedthrough (solved by iteration).
    pub loop_links: Vec<usize>,
    /// The SSP archive the system was read from, whose extracted FMUs it runs.
    pub archive: Option<std::sync::Arc<crate::ssp::Archive>>,
}

/// The FMU directory of the workspace the master was built in ([`crate::fmu_dir`]: it
/// honours `$CARGO_TARGET_DIR`, as `cargo xtask fmus` does).
pub fn workspace_fmu_dir() -> PathBuf {
    crate::fmu_dir::fmu_dir(&Path::new(env!("CARGO_MANIFEST_DIR")).join(".."))
}

/// The FMI 3.0 FMUs of the workspace the master was built in (`fmi3/` in
/// [`workspace_fmu_dir`]).
pub fn workspace_fmu3_dir() -> PathBuf {
    crate::fmu_dir::fmu3_dir(&Path::new(env!("CARGO_MANIFEST_DIR")).join(".."))
}

/// The workspace's `<id>.fmu` of FMI version `v` ([`workspace_fmu_dir`] or
/// [`workspace_fmu3_dir`]), for the tests and benchmarks that open one FMU.
pub fn workspace_fmu(v: FmiVersion, id: &str) -> PathBuf {
    match v {
        FmiVersion::V2 => workspace_fmu_dir(),
        FmiVersion::V3 => workspace_fmu3_dir(),
    }
    .join(format!("{id}.fmu"))
}

/// Where `<Id>.fmu` is looked for: the workspace's FMU directory first when
/// `$CARGO_TARGET_DIR` names it, then `target/fmus` beside the JSON file's ancestors, then
/// the workspace's.
fn fmu_dirs(base: &Path) -> Vec<PathBuf> {
    let workspace = workspace_fmu_dir();
    let explicit = std::env::var_os("CARGO_TARGET_DIR").map(|_| workspace.clone());
    let mut dirs: Vec<PathBuf> = explicit.into_iter().collect();
    dirs.extend(
        base.ancestors()
            .map(|a| a.join("target/fmus"))
            .filter(|d| d.is_dir()),
    );
    dirs.push(workspace);
    dirs
}

impl System {
    /// Read, validate and resolve `path`.
    pub fn load(path: impl AsRef<Path>) -> Result<System, Error> {
        System::load_with(path, None)
    }

    /// [`System::load`], with the FMUs of version `fmi` for the components named by model
    /// identifier ([`SystemFile::use_fmi`]) when given.
    pub fn load_with(path: impl AsRef<Path>, fmi: Option<FmiVersion>) -> Result<System, Error> {
        let path = path.as_ref();
        if path
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("ssp"))
        {
            return System::load_ssp(path, fmi);
        }
        let text = std::fs::read_to_string(path)
            .map_err(|e| Error::new("system", "read", format!("{}: {e}", path.display())))?;
        let mut file = SystemFile::parse(&text).map_err(|mut e| {
            e.message = format!("{}: {}", path.display(), e.message);
            e
        })?;
        if let Some(v) = fmi {
            file.use_fmi(v);
        }
        let base = path.parent().unwrap_or(Path::new(".")).to_path_buf();
        System::new(file, base)
    }

    /// An SSP archive ([`crate::ssp::import`]): its FMUs are extracted to a temporary
    /// directory that lives as long as the system; errors name the archive's elements.
    fn load_ssp(path: &Path, fmi: Option<FmiVersion>) -> Result<System, Error> {
        if let Some(v) = fmi {
            return Err(Error::new(
                "system",
                "--fmi",
                format!(
                    "{}: an SSP archive carries its FMUs; --fmi {v} picks FMUs by model \
                     identifier in a JSON system",
                    path.display()
                ),
            ));
        }
        let archive = crate::ssp::import(path)?;
        let base = path.parent().unwrap_or(Path::new(".")).to_path_buf();
        let mut sys = System::new(archive.file.clone(), base).map_err(|e| {
            let mut e = archive.locate(e);
            e.message = format!("{}: {}", path.display(), e.message);
            e
        })?;
        archive.check_units(&sys).map_err(|mut e| {
            e.message = format!("{}: {}", path.display(), e.message);
            e
        })?;
        sys.archive = Some(std::sync::Arc::new(archive));
        Ok(sys)
    }

    pub fn new(file: SystemFile, base: PathBuf) -> Result<System, Error> {
        file.check()?;
        let dirs = fmu_dirs(&base);
        let mut opened: HashMap<PathBuf, std::sync::Arc<Fmu>> = HashMap::new();
        let mut fmus = Vec::new();
        let mut fmu_paths = Vec::new();
        for (i, c) in file.components.iter().enumerate() {
            // The FMI 3.0 FMUs are packaged beside the 2.0 ones, in `fmi3/`.
            let sub = match c.fmi {
                Some(FmiVersion::V3) => "fmi3",
                _ => "",
            };
            let p = if c.fmu.ends_with(".fmu") {
                base.join(&c.fmu)
            } else {
                dirs.iter()
                    .map(|d| d.join(sub).join(format!("{}.fmu", c.fmu)))
                    .find(|p| p.exists())
                    .ok_or_else(|| {
                        invalid(
                            &format!("$.components[{i}].fmu"),
                            format!(
                                "no {}.fmu in {} (run `cargo xtask fmus`)",
                                c.fmu,
                                dirs.iter()
                                    .map(|d| d.join(sub).display().to_string())
                                    .collect::<Vec<_>>()
                                    .join(", ")
                            ),
                        )
                    })?
            };
            fmu_paths.push(p.clone());
            let fmu = match opened.get(&p) {
                Some(f) => f.clone(),
                None => {
                    if !p.exists() {
                        return Err(invalid(
                            &format!("$.components[{i}].fmu"),
                            format!("{}: no such file", p.display()),
                        ));
                    }
                    let f = std::sync::Arc::new(Fmu::open(&p)?);
                    opened.insert(p, f.clone());
                    f
                }
            };
            if let Some(v) = c.fmi
                && v != fmu.version()
            {
                return Err(invalid(
                    &format!("$.components[{i}].fmi"),
                    format!(
                        "\"{v}\", but {} is an FMI {} FMU",
                        fmu_paths[i].display(),
                        fmu.version()
                    ),
                ));
            }
            for k in c.parameters.keys() {
                if fmu.info.variable(k).is_none() {
                    return Err(invalid(
                        &format!("$.components[{i}].parameters.{k}"),
                        format!("{} ({}) has no variable named \"{k}\"", c.name, c.fmu),
                    ));
                }
            }
            if file.experiment.coupling.is_some() && !fmu.info.can_get_and_set_fmu_state {
                return Err(invalid(
                    &format!("$.components[{i}].fmu"),
                    format!("{}: iterative coupling needs canGetAndSetFMUstate", c.fmu),
                ));
            }
            fmus.push(fmu);
        }
        let info = |c: usize| -> &ModelInfo { &fmus[c].info };
        let resolve = |path: String, s: &str| -> Result<Port, Error> {
            let (inst, var) = split_name(s).expect("checked");
            let component = file.index(inst).expect("checked");
            let variable = info(component)
                .variables
                .iter()
                .position(|v| v.name == var)
                .ok_or_else(|| {
                    invalid(
                        &path,
                        format!(
                            "\"{s}\": {inst} ({}) has no variable named \"{var}\"",
                            file.components[component].fmu
                        ),
                    )
                })?;
            Ok(Port {
                component,
                variable,
            })
        };
        let mut links = Vec::new();
        for (i, c) in file.connections.iter().enumerate() {
            let p = format!("$.connections[{i}]");
            let to = resolve(format!("{p}.to"), &c.to)?;
            let tv = &info(to.component).variables[to.variable];
            if tv.causality != Causality::Input {
                return Err(invalid(
                    &format!("{p}.to"),
                    format!("{} is not an input (causality {})", c.to, tv.causality),
                ));
            }
            let mut from = Vec::new();
            let sources = c.sources();
            for (j, s) in sources.iter().enumerate() {
                let q = match c.from {
                    Sources::One(_) => format!("{p}.from"),
                    Sources::Sum(_) => format!("{p}.from[{j}]"),
                };
                let port = resolve(q.clone(), s)?;
                let v = &info(port.component).variables[port.variable];
                if v.causality != Causality::Output {
                    return Err(invalid(
                        &q,
                        format!("{s} is not an output (causality {})", v.causality),
                    ));
                }
                if !connectable(v.ty, tv.ty) {
                    let version = |k: usize| info(k).fmi_version;
                    return Err(invalid(
                        &q,
                        format!(
                            "type mismatch: {s} is {}, {} is {}",
                            v.type_name(version(port.component)),
                            c.to,
                            tv.type_name(version(to.component))
                        ),
                    ));
                }
                if v.is_array() {
                    return Err(invalid(
                        &q,
                        format!("{s} is an array: arrays cannot be connected"),
                    ));
                }
                from.push(port);
            }
            if tv.is_array() {
                return Err(invalid(
                    &format!("{p}.to"),
                    format!("{} is an array: arrays cannot be connected", c.to),
                ));
            }
            if tv.kind == Kind::Clock {
                return Err(invalid(&p, "Clock connections are not supported"));
            }
            let numeric = matches!(tv.kind, Kind::Real | Kind::Integer | Kind::Enumeration);
            if !numeric && (c.factor != 1.0 || c.offset != 0.0) {
                return Err(invalid(
                    &p,
                    format!(
                        "{} is {}: factor and offset need numbers",
                        c.to,
                        tv.kind.as_str()
                    ),
                ));
            }
            if tv.kind != Kind::Real && sources.len() > 1 {
                return Err(invalid(
                    &p,
                    format!("{} is {}: sums need Real variables", c.to, tv.kind.as_str()),
                ));
            }
            links.push(Link {
                from,
                to,
                kind: tv.kind,
                factor: c.factor,
                offset: c.offset,
            });
        }
        if let Some(vars) = &file.recording.variables {
            for (i, v) in vars.iter().enumerate() {
                resolve(format!("$.recording.variables[{i}]"), v)?;
            }
        }
        let n = file.components.len();
        let order = match &file.experiment.order {
            Some(o) => o.iter().map(|s| file.index(s).expect("checked")).collect(),
            None => derive_order(n, &links),
        };
        let mut sys = System {
            file,
            base,
            fmus,
            fmu_paths,
            links,
            order,
            loop_links: Vec::new(),
            archive: None,
        };
        let (loop_links, cycle) = sys.feedthrough_loops();
        if let Some(cycle) = cycle
            && sys.file.experiment.algebraic_loops.method == LoopMethod::Off
        {
            return Err(invalid(
                "$.connections",
                format!(
                    "algebraic loop (a cycle of direct feedthrough): {cycle}; set \
                     experiment.algebraic_loops.method to \"fixed-point\" or \"newton\""
                ),
            ));
        }
        sys.loop_links = loop_links;
        Ok(sys)
    }

    /// The `.fmu` file of each component (a worker running this system needs them).
    pub fn fmu_paths(&self) -> &[PathBuf] {
        &self.fmu_paths
    }

    pub fn port_name(&self, p: Port) -> String {
        format!(
            "{}.{}",
            self.file.components[p.component].name,
            self.fmus[p.component].info.variables[p.variable].name
        )
    }

    /// The links whose input is on a cycle of direct feedthrough, and one such cycle named
    /// `a.y -> b.u -> b.y -> a.u -> a.y`. Nodes are ports; edges go from each source
    /// output to the input it drives, and from an input to every output of the same
    /// component that depends on it directly (`ModelStructure/Outputs`).
    fn feedthrough_loops(&self) -> (Vec<usize>, Option<String>) {
        let mut ids: BTreeMap<Port, usize> = BTreeMap::new();
        let mut ports = Vec::new();
        let mut id = |p: Port, ports: &mut Vec<Port>| {
            *ids.entry(p).or_insert_with(|| {
                ports.push(p);
                ports.len() - 1
            })
        };
        let mut edges: Vec<(usize, usize)> = Vec::new();
        for l in &self.links {
            let t = id(l.to, &mut ports);
            for &f in &l.from {
                let s = id(f, &mut ports);
                edges.push((s, t));
            }
        }
        // input -> outputs that feed through (only outputs used by some link matter).
        let snapshot = ports.clone();
        for &u in &snapshot {
            let info = &self.fmus[u.component].info;
            if info.variables[u.variable].causality != Causality::Input {
                continue;
            }
            for &y in &snapshot {
                let v = &info.variables[y.variable];
                if y.component == u.component
                    && v.causality == Causality::Output
                    && v.dependencies
                        .as_ref()
                        .is_none_or(|d| d.contains(&u.variable))
                {
                    edges.push((ids[&u], ids[&y]));
                }
            }
        }
        let n = ports.len();
        let mut adj = vec![Vec::new(); n];
        for &(a, b) in &edges {
            adj[a].push(b);
        }
        let scc = tarjan(&adj);
        let mut size = vec![0usize; n];
        for &c in &scc {
            size[c] += 1;
        }
        let on_cycle = |v: usize| size[scc[v]] > 1 || adj[v].contains(&v);
        let loop_links = self
            .links
            .iter()
            .enumerate()
            .filter(|(_, l)| on_cycle(ids[&l.to]))
            .map(|(i, _)| i)
            .collect();
        let cycle = (0..n).find(|&v| on_cycle(v)).map(|start| {
            // Breadth-first within the component back to `start`.
            let mut prev = vec![usize::MAX; n];
            let mut queue = std::collections::VecDeque::from([start]);
            let mut end = start;
            'bfs: while let Some(v) = queue.pop_front() {
                for &w in &adj[v] {
                    if scc[w] != scc[start] {
                        continue;
                    }
                    if w == start {
                        end = v;
                        break 'bfs;
                    }
                    if prev[w] == usize::MAX {
                        prev[w] = v;
                        queue.push_back(w);
                    }
                }
            }
            let mut path = vec![start];
            let mut v = end;
            while v != start {
                path.push(v);
                v = prev[v];
            }
            path[1..].reverse();
            path.push(start);
            path.iter()
                .map(|&v| self.port_name(ports[v]))
                .collect::<Vec<_>>()
                .join(" -> ")
        });
        (loop_links, cycle)
    }
}

/// The strongly connected component of each vertex: `comp[v]`, by petgraph's Tarjan.
fn tarjan(adj: &[Vec<usize>]) -> Vec<usize> {
    let mut g = petgraph::Graph::<(), ()>::with_capacity(adj.len(), 0);
    let nodes: Vec<_> = (0..adj.len()).map(|_| g.add_node(())).collect();
    for (v, out) in adj.iter().enumerate() {
        for &w in out {
            g.add_edge(nodes[v], nodes[w], ());
        }
    }
    let mut comp = vec![0; adj.len()];
    for (c, members) in petgraph::algo::tarjan_scc(&g).iter().enumerate() {
        for m in members {
            comp[m.index()] = c;
        }
    }
    comp
}

/// A Gauss-Seidel order from the connections: repeatedly take the first (in declaration
/// order) component all of whose sources are already placed; when every remaining one
/// waits on another (a cycle), take the one with the fewest unplaced sources. Written here
/// rather than petgraph's `toposort`: that one fails on a cycle, where this order must still
/// exist (the loop is iterated), and its order does not follow the file's declaration order.
fn derive_order(n: usize, links: &[Link]) -> Vec<usize> {
    let mut placed = vec![false; n];
    let mut order = Vec::new();
    while order.len() < n {
        let waiting = |c: usize| {
            let mut srcs: Vec<usize> = links
                .iter()
                .filter(|l| l.to.component == c)
                .flat_map(|l| l.from.iter().map(|p| p.component))
                .filter(|&s| s != c && !placed[s])
                .collect();
            srcs.sort_unstable();
            srcs.dedup();
            srcs.len()
        };
        let next = (0..n)
            .filter(|&c| !placed[c])
            .min_by_key(|&c| (waiting(c), c))
            .expect("some left");
        placed[next] = true;
        order.push(next);
    }
    order
}

/// Whether an output of type `from` may drive an input of type `to`: equal types, or two
/// floating-point types (Float32 and Float64), or Int32 and Enumeration (2.0 describes
/// enumerations as integers).
fn connectable(from: Type, to: Type) -> bool {
    from == to
        || (from.kind() == Kind::Real && to.kind() == Kind::Real)
        || matches!(
            (from, to),
            (Type::Int32, Type::Enumeration) | (Type::Enumeration, Type::Int32)
        )
}
