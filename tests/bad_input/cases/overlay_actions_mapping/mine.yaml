actions: {push: {}}
