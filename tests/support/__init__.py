"""What the tests share and do not test themselves: independent readings of the spec
(spec_model, display_model, boundary_oracle), hypothesis strategies, bixel files built by
hand, and the README's code blocks."""
