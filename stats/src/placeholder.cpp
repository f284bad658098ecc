namespace mightysim::stats {}
