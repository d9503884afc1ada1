"""The package list of the wheel (the metadata is in pyproject.toml).

Everything installs under ``arena``: the repository keeps ``controllers/``, ``worlds/``,
``robots/`` and ``assets/`` at its top, and the wheel maps them to ``arena.controllers`` (a
package) and to the data folders ``arena/worlds``, ``arena/robots`` and ``arena/assets``
(:mod:`arena.config.resources` finds them in either layout). An editable install maps them
the same way, so ``arena.controllers`` imports from a checkout too.
"""

from setuptools import find_namespace_packages, find_packages, setup

#: the repository's top-level folders that install inside the package, and their data files
MAPPED = {"controllers": ["*.md"], "worlds": ["*.yaml", "*.md"], "robots": ["*.yaml", "*.md"],
          "assets": ["*.yaml", "*.png", "*.pgm", "*.md"]}

packages = find_packages(include=["arena", "arena.*"])
package_dir = {}
package_data = {}
for top, patterns in MAPPED.items():
    package_dir[f"arena.{top}"] = top
    for sub in ["", *find_namespace_packages(top, exclude=["*__pycache__*"])]:
        name = f"arena.{top}" + (f".{sub}" if sub else "")
        packages.append(name)
        package_data[name] = patterns

setup(packages=packages, package_dir=package_dir, package_data=package_data)
