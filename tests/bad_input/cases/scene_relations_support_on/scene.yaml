objects: [table, shelf, a]
supports: [table, shelf]
relations: ['shelf on table', 'a on shelf']
