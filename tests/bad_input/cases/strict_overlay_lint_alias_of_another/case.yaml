argv:
- ontology
- lint
- mine.yaml
exit: 1
message: alias 'pick_and_place' is already the (name|alias) of 'put_on_top'
