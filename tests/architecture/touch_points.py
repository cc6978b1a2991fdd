#!/usr/bin/env python3
"""The file lists of docs/development.md's "How to add ..." sections, checked against the code.

Each list in the docs follows a line `<!-- touch-points: KIND -->` and names files in backticks. For
each kind this script derives from the code which files such an addition must touch, and fails, naming
the kind and the difference, when the docs and the code disagree. It also checks the rules that keep
the lists short: no dynamic_cast on a task type outside envs/, task types named only in their own
files or a task's capabilities, the built-in mixing functions and the methods listed once.
Run from anywhere: touch_points.py SOURCE_DIR."""

import pathlib
import re
import sys

root = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else ".").resolve()
code_dirs = ["core", "tabular", "neural", "envs", "experiments", "apps", "python/src", "fuzz", "bench"]
failures = []


def code_files():
    for d in code_dirs:
        for p in sorted((root / d).rglob("*")):
            if p.suffix in (".cpp", ".hpp", ".in") and p.is_file():
                yield p


def rel(p):
    return str(p.relative_to(root))


def documented(kind):
    text = (root / "docs/development.md").read_text()
    marker = f"<!-- touch-points: {kind} -->"
    if marker not in text:
        failures.append(f"docs/development.md has no list for {kind}")
        return set()
    block = text.split(marker, 1)[1].split("\n\n", 1)[0]
    return set(re.findall(r"^- `([^`]+)`", block, flags=re.M))


def compare(kind, derived):
    docs = documented(kind)
    if docs != derived:
        failures.append(f"{kind}: docs/development.md lists {sorted(docs)}, the code needs {sorted(derived)}")


def strip_comments(text):
    return "\n".join(line.split("//", 1)[0] for line in text.splitlines())


sources = {rel(p): strip_comments(p.read_text()) for p in code_files()}

# A built-in mixing function: the list in psi.hpp and every overload set over the built-ins (a visitor
# without a fallback, so that a missing overload does not compile). Smooth stands for any built-in.
overloads = {f for f, text in sources.items() if re.search(r"\(const Smooth&", text)}
compare("mixing-function", {"core/include/gdcbf/core/psi.hpp", *overloads, "proofs/README.md"})
for f, text in sources.items():
    if f != "core/include/gdcbf/core/psi.hpp" and re.search(r'"maximum",\s*"smooth",\s*"additive"', text):
        failures.append(f"{f}: lists the built-in mixing functions by hand (derive them from core/psi.hpp)")

# A task: its files, its registration in the one list, the build, the docs.
registry = sources["envs/src/registry.cpp"]
families = sorted(set(re.findall(r"&(\w+)_registrations\b", registry)))
if not families:
    failures.append("envs/src/registry.cpp lists no task family")
for family in families:
    # A family is a file pair (NAME.cpp, NAME_behaviour.cpp) or a folder NAME/ (task.cpp, behaviour.cpp
    # and the parts they share) under envs/src/.
    folder = any(f.startswith(f"envs/src/{family}/") for f in sources)
    task_file, behaviour_file = ((f"envs/src/{family}/task.cpp", f"envs/src/{family}/behaviour.cpp") if folder
                                 else (f"envs/src/{family}.cpp", f"envs/src/{family}_behaviour.cpp"))
    for path in (f"envs/include/gdcbf/envs/{family}.hpp", task_file, behaviour_file):
        if path not in sources:
            failures.append(f"task family {family}: {path} is missing (a family's files follow docs/development.md)")
    defined = [f for f, t in sources.items() if re.search(rf"std::vector<TaskRegistration>\s+{family}_registrations\(\)\s*\{{", t)]
    if defined != [behaviour_file]:
        failures.append(f"task family {family}: its registrations are defined in {defined}, not in {behaviour_file}")
compare("task", {"envs/include/gdcbf/envs/NAME.hpp", "envs/src/NAME.cpp", "envs/src/NAME_behaviour.cpp",
                 "envs/src/registry.cpp", "envs/CMakeLists.txt", "docs/tasks.md"})
task_types = r"(Task|DoubleIntegrator|BulletCircleRun|SafetyNavigation|MujocoVelocity)"
for f, text in sources.items():
    if f.startswith("envs/"):
        continue
    if re.search(rf"dynamic_cast<\s*(const\s+)?(envs::)?{task_types}\b", text):
        failures.append(f"{f}: casts a task to its type (ask the registry for a capability)")
    if "registered_as<" in text and not re.fullmatch(r"experiments/src/\w+_capabilities\.cpp", f):
        failures.append(f"{f}: names a task's type outside envs/ and its capabilities")

# A task's capabilities: one file each and one line of the list.
capabilities = sources["experiments/src/task_capabilities.cpp"]
for name in re.findall(r"(\w+)_capabilities\(\)\}", capabilities):
    if f"experiments/src/{name}_capabilities.cpp" not in sources:
        failures.append(f"capabilities {name}: experiments/src/{name}_capabilities.cpp is missing")
compare("capability", {"experiments/src/NAME_capabilities.cpp", "experiments/src/task_capabilities.cpp",
                       "experiments/CMakeLists.txt"})

# A method: one entry of methods() in agent_config.cpp; no other source spells the methods' names.
methods = re.findall(r'\{"([a-z0-9-]+)",\s*"', sources["neural/src/agent_config.cpp"])
if "bc-safe" not in methods:
    failures.append("neural/src/agent_config.cpp: methods() not found")
for f, text in sources.items():
    if f != "neural/src/agent_config.cpp" and re.search(r'"(gdcbf-smooth-table5|gdcbf-safe-episodes|bc-safe|bc-all)"', text):
        failures.append(f"{f}: names a method (methods() in neural/src/agent_config.cpp is the one list)")
compare("method", {"neural/src/agent_config.cpp", "docs/cli.md"})

# A verb: its file, its declaration, its line in main.cpp, the build, the docs.
main = sources["apps/main.cpp"]
for verb, registrar in re.findall(r'add\("([a-z]+)",[^;]*?gdcbf::app::(register_\w+)\)', main, flags=re.S):
    files = [f for f, t in sources.items() if re.search(rf"Runner {registrar}\(CLI::App& verb\)", t)]
    if len(files) != 1 or not re.fullmatch(r"apps/verb_\w+\.cpp", files[0]):
        failures.append(f"verb {verb}: {registrar} is defined in {files}, not in one apps/verb_*.cpp")
    if f"Runner {registrar}(CLI::App& app);" not in sources["apps/verbs.hpp"]:
        failures.append(f"verb {verb}: apps/verbs.hpp does not declare {registrar}")
    if f"gdcbf {verb}" not in (root / "docs/cli.md").read_text():
        failures.append(f"verb {verb}: docs/cli.md does not describe it")
compare("verb", {"apps/verb_NAME.cpp", "apps/verbs.hpp", "apps/main.cpp", "apps/CMakeLists.txt", "docs/cli.md"})

# Every public header is findable from docs/library.md.
library = (root / "docs/library.md").read_text()
for lib in ("core", "envs", "tabular", "neural", "experiments"):
    for header in sorted((root / lib / "include").rglob("*.hpp")):
        name = str(header.relative_to(root / lib / "include"))
        if f"`{name}`" not in library:
            failures.append(f"docs/library.md does not name the public header {name}")

for f in failures:
    print("FAIL:", f)
print(f"touch points: {len(failures)} failed")
sys.exit(1 if failures else 0)
