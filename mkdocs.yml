site_name: Attitude Lab
site_description: Batched simulation of spacecraft and quadrotor attitude control, with the controllers from the literature
docs_dir: docs
site_dir: site
strict: true
hooks:
  - docs/hooks.py
exclude_docs: |
  hooks.py
  *.ipynb
  screenshots/
plugins:
  - search
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          paths: [.]
          options:
            docstring_style: sphinx
            show_source: false
            show_root_heading: true
            members_order: source
            heading_level: 2
nav:
  - Home: index.md
  - Python library: reference/python-api.md
  - Component contracts: reference/components.md
  - Scenario format: reference/scenario-format.md
  - REST API: reference/rest-api.md
  - Papers:
      - Hu & Niu 2017: papers/hu2017.md
      - Hu et al. 2011: papers/hu2011.md
      - Mehrabian & Khorasani 2015: papers/mehrabian2015.md
      - Dong, Hu & Ma 2016: papers/dong2016.md
      - Xuan-Mung et al. 2025: papers/xuanmung2025.md
