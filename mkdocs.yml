site_name: arena
site_description: A 2D robot simulator and arena game engine (McGough, Robotics)
repo_name: arena
docs_dir: docs
site_dir: site
strict: true
exclude_docs: |
  reference/gen_pages.py

theme:
  name: material
  features:
    - navigation.sections
    - navigation.top
    - content.code.copy
  palette:
    - scheme: default
      toggle: {icon: material/brightness-7, name: dark mode}
    - scheme: slate
      toggle: {icon: material/brightness-4, name: light mode}

plugins:
  - search
  - gen-files:
      scripts:
        - docs/reference/gen_pages.py
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          options:
            docstring_style: google
            show_source: false
            show_root_heading: true
            members_order: source
            filters: ["!^_"]

markdown_extensions:
  - admonition
  - tables
  - toc:
      permalink: true
  - pymdownx.highlight
  - pymdownx.superfences
  - pymdownx.snippets:          # --8<-- "examples/x.py": the page shows the file as it is
      base_path: ["."]
      check_paths: true

nav:
  - Home: index.md
  - Quickstart: quickstart.md
  - Install: install.md
  - Tutorials:
      - A lidar controller: tutorials/lidar.md
      - A bug comparison: tutorials/bug_comparison.md
      - A game: tutorials/game.md
      - Gymnasium training: tutorials/gym.md
  - Guides:
      - Scenarios, worlds and robots: guide/scenarios.md
      - World coordinates and maps: world.md
      - Drive systems: guide/drives.md
      - Sensors: guide/sensors.md
      - Navigation controllers: guide/navigation.md
      - Navigation robustness: nav_robustness.md
      - Batch experiments: guide/batch.md
      - Live view and rendering: guide/view.md
      - Games: guide/games.md
      - Gymnasium: guide/gym.md
      - Many agents: many-agents.md
      - Pictures for a paper: pictures.md
      - The book's exercises: book_exercises.md
      - Speed: guide/speed.md
      - Swarm scale: swarm.md
  - Gallery: gallery.md
  - Architecture: architecture.md
  - Design decisions: design.md
  - Development: development.md
  - Reliability: reliability.md
  - Reference:
      - Command line: reference/cli.md
      - Scenario keys: reference/keys/scenario.md
      - World keys: reference/keys/world.md
      - Robot keys: reference/keys/robot.md
      - Drive keys: reference/keys/drives.md
      - Sensor keys: reference/keys/sensors.md
      - Shape keys: reference/keys/shapes.md
      - Behaviour keys: reference/keys/behaviors.md
      - Scenario sections: reference/keys/sections.md
      - Experiment keys: reference/keys/experiment.md
      - Python API: reference/api.md
