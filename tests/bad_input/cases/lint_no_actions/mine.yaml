nothing: here
