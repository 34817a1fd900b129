format: jb-book
root: intro
parts:
  - caption: Reproducing the paper
    chapters:
      - file: executed/01_model
      - file: executed/02_linear_afc
      - file: executed/03_optimum_tuning
  - caption: Back matter
    chapters:
      - file: references
