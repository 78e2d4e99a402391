// The kernel-keyring secret store: a remembered password is found by a new store without asking.
#include <gtest/gtest.h>

#include <unistd.h>

#include "ks/deploy/keyring_secret_store.h"

using namespace ks::deploy;

TEST(KeyringSecretStore, RemembersAcrossStoresWithoutAskingAndForgetAsksAgain)
{
    std::string why;
    ASSERT_TRUE(KeyringSecretStore::available(&why))
        << "the Linux kernel keyring must work on the CI machine (it did when this was written): " << why;
    const std::string prefix = "kobuki-studio-test:" + std::to_string(getpid()) + ":";
    const std::string key = passwordKey("admin", "172.22.11.2", 22);
    int asked = 0;
    auto ask = [&](const std::string &) -> std::optional<std::string> {
        ++asked;
        return std::string("typed");
    };
    {
        KeyringSecretStore first(ask, 60, prefix);
        EXPECT_EQ(first.secret(key, "Password: "), std::optional<std::string>("typed"));
        EXPECT_EQ(asked, 1) << "an unknown secret is asked for";
        first.remember(key, "s3cret");
    }
    KeyringSecretStore second(ask, 60, prefix);
    EXPECT_EQ(second.secret(key, "Password: "), std::optional<std::string>("s3cret"))
        << "a password that worked must come back from the keyring in a new store (another IDE start)";
    EXPECT_EQ(asked, 1) << "a remembered password must not be asked for again";
    second.forget(key);
    EXPECT_EQ(second.secret(key, "Password: "), std::optional<std::string>("typed"));
    EXPECT_EQ(asked, 2) << "after forget (a refused password) the store asks again";
    EXPECT_EQ(second.backendName(), "Linux kernel keyring");
}
