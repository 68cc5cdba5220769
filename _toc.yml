format: jb-book
root: book/index
chapters:
- file: book/01_introduction
- file: book/02_model
- file: book/03_hopf
- file: book/04_conicity
- file: book/05_cycles
- file: book/05b_codim2
- file: book/06_conclusions
- file: book/explorer
- file: book/recovering_table1
- file: book/errata
- file: book/performance
- file: book/reproduction_report
