argv:
- affordance
- '{examples}/push_apple_to_pedestal.yaml'
- --main
- green_apple
- --primary
- pedestal
- --secondary
- pedestal
exit: 2
message: '--secondary: ''pedestal'' is also primary'
