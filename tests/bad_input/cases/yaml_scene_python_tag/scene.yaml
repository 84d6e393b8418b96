a: !!python/object/apply:os.system [ls]
